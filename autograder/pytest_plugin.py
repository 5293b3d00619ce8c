"""pytest fixtures that run a lab's check module as a test suite against one notebook.

``pytest autograder/checks/lab1.py --notebook path/to/lab1.ipynb [--student-id ID]`` executes the
notebook's student cells once (in this process, so only for trusted notebooks) and gives every
check the ``student`` and ``rng`` fixtures it expects. Use ``course grade`` for untrusted work.
"""
from __future__ import annotations

import pytest

from autograder import framework, runner

__all__ = ["pytest_addoption", "student", "rng", "_notebook_namespace"]


def pytest_addoption(parser):
    group = parser.getgroup("autograder")
    group.addoption("--notebook", action="store", default=None, help="notebook whose functions the checks call")
    group.addoption("--student-id", action="store", default="anonymous", help="student id that seeds the inputs")


@pytest.fixture(scope="session")
def _notebook_namespace(request):
    path = request.config.getoption("--notebook")
    if not path:
        pytest.skip("no --notebook given: these are checks for a lab notebook")
    ns, _errors = runner.execute_notebook(runner.read_notebook(path))
    return ns


@pytest.fixture
def student(_notebook_namespace):
    """The notebook's functions, called through plain data."""
    return runner.NamespaceStudent(_notebook_namespace)


@pytest.fixture
def rng(request):
    """The generator the check gets when grading: seeded by (lab, student id, check name)."""
    lab = getattr(request.module, "LAB", request.module.__name__.rsplit(".", 1)[-1])
    spec = getattr(request.function, "__check__", None)
    name = spec.name if spec is not None else request.function.__name__
    return framework.check_rng(lab, request.config.getoption("--student-id"), name)
