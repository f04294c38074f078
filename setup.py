"""colcon's ament_python build runs setup.py; the package metadata is in setup.cfg."""
from setuptools import setup

setup()
