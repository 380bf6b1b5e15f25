"""catkin_python_setup() entry: every Python package under src/ (coverage_nav and its
sub-packages), found rather than listed, so a new sub-package is installed without an edit
here. Non-Python folders of src/ (the C++ components) hold no __init__.py and are skipped."""
from catkin_pkg.python_setup import generate_distutils_setup
from setuptools import find_packages, setup

setup(**generate_distutils_setup(
    packages=find_packages(where="src"),
    package_dir={"": "src"},
))
