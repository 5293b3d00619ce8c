"""Lets ``pytest autograder/checks/labN.py --notebook X.ipynb`` grade one notebook (see autograder.pytest_plugin)."""
from autograder.pytest_plugin import _notebook_namespace, pytest_addoption, rng, student  # noqa: F401
