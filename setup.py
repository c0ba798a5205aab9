from setuptools import setup
from catkin_pkg.python_setup import generate_distutils_setup

setup(**generate_distutils_setup(packages=['lab4', 'lab4.nodes'], package_dir={'': 'src'}))
