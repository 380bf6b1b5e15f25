"""catkin_python_setup() entry: the coverage_nav Python package lives in src/."""
from setuptools import setup
from catkin_pkg.python_setup import generate_distutils_setup

setup(**generate_distutils_setup(
    packages=["coverage_nav", "coverage_nav.planners", "coverage_nav.sim",
              "coverage_nav.ros", "coverage_nav.evaluation"],
    package_dir={"": "src"},
))
