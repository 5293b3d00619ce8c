"""Shared fixtures of the autograder tests: the toy course (one lab, two functions)."""
from pathlib import Path

import pytest

TOY = Path(__file__).parent / "fixtures" / "toycourse"


@pytest.fixture
def toy_root(monkeypatch):
    """The toy course folder, also exported as ``COURSE_ROOT`` so notebook helpers find its checks."""
    monkeypatch.setenv("COURSE_ROOT", str(TOY))
    return TOY
