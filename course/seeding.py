"""Per-student random inputs that are reproducible from the student id."""
from __future__ import annotations

import hashlib
import os

import numpy as np

__all__ = ["DEFAULT_STUDENT", "current_student_id", "student_seed", "student_rng"]

#: Used when no student id is known (a lab opened outside a course).
DEFAULT_STUDENT = "anonymous"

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
    return os.environ.get("COURSE_STUDENT_ID") or os.environ.get("JUPYTERHUB_USER") or DEFAULT_STUDENT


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
