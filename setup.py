from setuptools import setup
from catkin_pkg.python_setup import generate_distutils_setup

setup(**generate_distutils_setup(
    packages=['lab4', 'lab4.common', 'lab4.fairis', 'lab4.localization', 'lab4.maze', 'lab4.nodes', 'lab4.report',
              'lab4.tasks'],
    # The stand-in modules the FAIRIS runner serves to controllers (lab4.fairis.import_hook).
    package_data={'lab4.fairis': ['stand_in_modules/*.py', 'stand_in_modules/*.md', 'stand_in_modules/*/*.py',
                                  'stand_in_modules/*/*/*.py', 'stand_in_modules/*/*/*/*.py']},
    package_dir={'': 'src'}))
