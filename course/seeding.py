"""Per-student random inputs that are reproducible from the student id."""
from __future__ import annotations

import hashlib
import os

import numpy as np

__all__ = ["DEFAULT_STUDENT", "ID_VARIABLES", "current_student_id", "student_id_warning", "student_seed",
           "student_rng"]

#: Used when no student id is known (a lab opened outside a course).
DEFAULT_STUDENT = "anonymous"

#: The environment variables that name the student, in the order they are read.
ID_VARIABLES = ("COURSE_STUDENT_ID", "JUPYTERHUB_USER")

# Fixed salt: changing it changes every student's inputs, so it is part of the course.
_SALT = "control-course-kit/v1"


def current_student_id():
    """Return the id of the student running this code.

    The grader sets ``COURSE_STUDENT_ID``; JupyterHub sets ``JUPYTERHUB_USER``.
    Without either the default id is used, so a lab still runs.

    Returns
    -------
    str
        The student id.

    Examples
    --------
    >>> isinstance(current_student_id(), str)
    True
    """
    return next((os.environ[v] for v in ID_VARIABLES if os.environ.get(v)), DEFAULT_STUDENT)


def student_id_warning():
    """Return the warning ``check()`` prints when no student id is set, or ``None`` when one is.

    Without ``COURSE_STUDENT_ID`` or ``JUPYTERHUB_USER`` every input is drawn for the id
    ``anonymous``: the notebook runs, but on numbers that are not the student's, which the grader
    will not use. A student must hear that before working on them for hours.

    Returns
    -------
    str or None
        A few lines saying what is wrong and how to set the id.

    Examples
    --------
    >>> import os
    >>> saved = {v: os.environ.pop(v, None) for v in ID_VARIABLES}
    >>> "COURSE_STUDENT_ID" in student_id_warning()
    True
    >>> os.environ["COURSE_STUDENT_ID"] = "s1234567"
    >>> student_id_warning() is None
    True
    >>> for v, value in saved.items():
    ...     _ = os.environ.pop(v, None) if value is None else os.environ.__setitem__(v, value)
    """
    if any(os.environ.get(v) for v in ID_VARIABLES):
        return None
    bar = "!" * 100
    return (f"{bar}\n"
            f"WARNING: no student id is set, so this notebook's inputs are those of the id {DEFAULT_STUDENT!r}, not yours.\n"
            "The grader uses YOUR id: answers worked out on these numbers will not match your grade.\n"
            "Quit JupyterLab, then start it again with your id set:\n"
            "    export COURSE_STUDENT_ID=your-id    (Windows: set COURSE_STUDENT_ID=your-id)\n"
            "    .venv/bin/jupyter lab\n"
            "and re-run the notebook from the top (on the course's JupyterHub the id is set for you).\n"
            f"{bar}")


def student_seed(lab, student_id=None, purpose=""):
    """Return a 64-bit seed derived from the lab, the student and a purpose string.

    Parameters
    ----------
    lab : str
        Lab name, for example ``"lab1"``.
    student_id : str, optional
        Any text (spaces, quotes and non-Latin letters are fine); the current student by default.
    purpose : str, optional
        Separates independent streams, for example the name of a check.

    Returns
    -------
    int
        A seed in ``[0, 2**64)``.

    Examples
    --------
    >>> student_seed("lab1", "alice") == student_seed("lab1", "alice")
    True
    >>> student_seed("lab1", "alice") != student_seed("lab1", "bob")
    True
    """
    sid = current_student_id() if student_id is None else str(student_id)
    digest = hashlib.sha256("\x1f".join((_SALT, lab, sid, purpose)).encode("utf-8")).digest()
    return int.from_bytes(digest[:8], "little")


def student_rng(lab, student_id=None, purpose=""):
    """Return a :class:`numpy.random.Generator` seeded by :func:`student_seed`.

    Parameters
    ----------
    lab, student_id, purpose
        As in :func:`student_seed`.

    Returns
    -------
    numpy.random.Generator

    Examples
    --------
    >>> a = student_rng("lab2", "ana").uniform()
    >>> b = student_rng("lab2", "ana").uniform()
    >>> a == b
    True
    """
    return np.random.default_rng(student_seed(lab, student_id, purpose))
