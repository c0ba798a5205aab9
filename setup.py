from setuptools import setup
from catkin_pkg.python_setup import generate_distutils_setup

setup(**generate_distutils_setup(
    packages=['lab4', 'lab4.common', 'lab4.localization', 'lab4.maze', 'lab4.nodes', 'lab4.report', 'lab4.tasks'],
    package_dir={'': 'src'}))
