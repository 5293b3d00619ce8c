"""A lab's check module: load it, its total points, which lab's checks exercise a function.
"""
from __future__ import annotations

import importlib.util
import re
import sys
from pathlib import Path

from autograder import framework
from course import layout

__all__ = [
    "course_root",
    "load_checks",
    "check_module_path",
    "find_lab_of",
    "max_score",
]


def course_root():
    """The course folder: ``$COURSE_ROOT`` or the repository holding this package (see :mod:`course.layout`)."""
    return layout.course_root()


_MODULES = {}


def check_module_path(lab, root=None):
    """The path of ``lab``'s check module, without importing it (a quick test that the lab exists).

    Parameters
    ----------
    lab : str
    root : str or Path, optional
        Course folder (default :func:`course_root`).

    Returns
    -------
    Path

    Raises
    ------
    LookupError
        When ``lab`` is not a lab name or has no check module.

    Examples
    --------
    >>> check_module_path("lab1").name
    'lab1.py'
    """
    if not re.fullmatch(r"[A-Za-z0-9_]+", lab or ""):
        raise LookupError(f"not a lab name: {lab!r}")
    path = layout.CourseLayout(root).check_module(lab)
    if not path.is_file():
        raise LookupError(f"no checks for {lab} (looked for {path})")
    return path


def load_checks(lab, root=None):
    """Import ``<root>/autograder/checks/<lab>.py`` (cached per file and modification time).

    Parameters
    ----------
    lab : str
    root : str or Path, optional
        Course folder (default :func:`course_root`).

    Returns
    -------
    module

    Raises
    ------
    LookupError
        When the lab has no check module.
    """
    path = check_module_path(lab, root)
    key = (str(path.resolve()), path.stat().st_mtime_ns)
    if key in _MODULES:
        return _MODULES[key]
    package_file = Path(__file__).resolve().parent / "checks" / f"{lab}.py"
    name = f"autograder.checks.{lab}" if path.resolve() == package_file else f"_autograder_checks_{abs(hash(key))}_{lab}"
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    try:
        spec.loader.exec_module(module)
    except BaseException:
        sys.modules.pop(name, None)
        raise
    _MODULES[key] = module
    return module


def find_lab_of(function, root=None):
    """Return the only lab whose checks exercise ``function``, or ``None``."""
    hits = []
    for lab in layout.CourseLayout(root).check_lab_names():
        try:
            module = load_checks(lab, root)
        except Exception:
            continue
        if framework.checks_of(module, function=function):
            hits.append(lab)
    return hits[0] if len(hits) == 1 else None


def max_score(module, hidden=None):
    """Total points of a check module (all checks by default)."""
    return float(sum(f.__check__.points for f in framework.checks_of(module, hidden=hidden)))
