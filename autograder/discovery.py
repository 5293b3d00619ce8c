"""Which submissions a folder holds for a lab, and a clear error when it holds none or the wrong ones.

``course grade LAB FOLDER`` expects nbgrader's ``submitted/`` folder (``<student>/<LAB>/<LAB>.ipynb``)
or a flat folder of ``<student>.ipynb``. A folder one level too deep (one student's folder, or
one student's lab folder) or a folder of another lab's work is refused with a message that says
what was expected and what was found, instead of grading nothing (or a student called ``lab1``).
"""
from __future__ import annotations

import os
from pathlib import Path

from course.layout import CourseLayout

__all__ = ["SubmissionLayoutError", "known_labs", "find_submissions", "notebook_warning"]

EXPECTED = ("expected nbgrader's layout <student>/{lab}/{lab}.ipynb (the submitted/ folder) "
            "or a flat folder of <student>.ipynb")


class SubmissionLayoutError(ValueError):
    """The submissions folder holds no submission of the lab, or is laid out wrongly."""


def known_labs(root):
    """Return the labs that have checks (``autograder/checks/<lab>.py``), in natural order.

    Parameters
    ----------
    root : Path

    Returns
    -------
    list of str

    Examples
    --------
    >>> known_labs("/nonexistent")
    []
    """
    return CourseLayout(root).check_lab_names()


def _describe(folder, lab, labs):
    """What the folder holds, in words, for the error message."""
    entries = sorted(os.scandir(folder), key=lambda e: e.name)
    names = [e.name for e in entries if not e.name.startswith(".")]
    notebooks = [n for n in names if n.endswith(".ipynb")]
    if folder.name == lab or (notebooks and Path(notebooks[0]).stem == lab):
        return (f"{folder} looks like ONE student's {lab} folder (it holds {', '.join(notebooks) or 'no notebook'}); "
                f"pass the folder that holds the student folders (nbgrader's submitted/)")
    if any(e.is_dir(follow_symlinks=False) and e.name in labs for e in entries):
        held = [n for n in names if n in labs]
        return (f"{folder} looks like ONE student's folder (it holds {', '.join(held)}/); "
                f"pass its parent folder (nbgrader's submitted/)")
    other = {}
    for e in entries:
        if e.is_dir(follow_symlinks=False):
            try:
                for sub in os.scandir(e.path):
                    if sub.is_dir(follow_symlinks=False) and sub.name != lab:
                        other[sub.name] = other.get(sub.name, 0) + 1
            except OSError:
                continue
    if other:
        found = ", ".join(f"{k} ({n} student{'s' if n > 1 else ''})" for k, n in sorted(other.items()))
        return f"found work for {found} but none for {lab}"
    shown = ", ".join(names[:8]) + (" ..." if len(names) > 8 else "")
    return f"found {len(names)} entries ({shown or 'empty folder'}), none of them a {lab} submission"


def find_submissions(folder, lab, root=None, lister=None):
    """Return the submissions of ``lab`` in ``folder``, refusing a wrong folder.

    Parameters
    ----------
    folder : Path
    lab : str
    root : Path, optional
        Course folder (its labs name the folders that are labs, not students).
    lister : callable, optional
        ``lister(folder, lab) -> [(student_id, path)]`` (default :func:`autograder.batch.list_submissions`).

    Returns
    -------
    list of (str, Path or None)

    Raises
    ------
    SubmissionLayoutError
        No submission of ``lab`` was found, or a "student" id is a lab name (a folder one level too deep).
    """
    if lister is None:
        from autograder.batch import list_submissions as lister
    folder = Path(folder)
    labs = set(known_labs(root)) if root is not None else set()
    labs.add(lab)
    if not folder.is_dir():
        raise SubmissionLayoutError(f"{folder} is not a folder; {EXPECTED.format(lab=lab)}")
    subs = lister(folder, lab)
    if not subs:
        raise SubmissionLayoutError(f"no {lab} submissions in {folder}: {_describe(folder, lab, labs)}; "
                                    + EXPECTED.format(lab=lab))
    as_labs = [sid for sid, _ in subs if sid in labs]
    if as_labs:
        raise SubmissionLayoutError(f"{folder} holds a notebook named {as_labs[0]}.ipynb, which would be graded as "
                                    f"a student called {as_labs[0]!r}: {_describe(folder, lab, labs)}; "
                                    + EXPECTED.format(lab=lab))
    return subs


def notebook_warning(student_id, path, lab):
    """A note when a student's notebook is not named ``<lab>.ipynb`` or the lab folder holds several.

    Parameters
    ----------
    student_id : str
    path : Path or None
    lab : str

    Returns
    -------
    str or None

    Examples
    --------
    >>> notebook_warning("ana", None, "lab1") is None
    True
    """
    if path is None:
        return None
    path = Path(path)
    if path.parent.name == lab:  # nbgrader layout
        others = sorted(p.name for p in path.parent.glob("*.ipynb") if p != path)
        if path.stem != lab:
            return (f"graded {lab}/{path.name}: no {lab}.ipynb was submitted"
                    + (f" (also found {', '.join(others)})" if others else ""))
        if others:
            return f"graded {lab}/{path.name}; also submitted and not graded: {', '.join(others)}"
    return None
