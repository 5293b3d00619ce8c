"""The Examples sections of the library's docstrings run and give what they show."""
import doctest
import importlib
import pkgutil

import pytest

import autograder
import course
import coursekit
import sim


def _modules():
    names = []
    for pkg in (course, sim, autograder, coursekit):
        for info in pkgutil.walk_packages(pkg.__path__, pkg.__name__ + "."):
            # nbgrader_config is a configuration script for nbgrader (it calls get_config()), not a module;
            # a lab's check module is loaded by the grader from its file, not imported as a library.
            if ".commands." in info.name or info.name.endswith(("__main__", "nbgrader_config")) \
                    or info.name.startswith("autograder.checks"):
                continue
            names.append(info.name)
    return sorted(names)


@pytest.mark.parametrize("name", _modules())
def test_docstring_examples(name, monkeypatch):
    monkeypatch.setenv("MPLBACKEND", "Agg")
    module = importlib.import_module(name)
    result = doctest.testmod(module, optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE, verbose=False)
    assert result.failed == 0, f"{name}: {result.failed} docstring example(s) failed"
