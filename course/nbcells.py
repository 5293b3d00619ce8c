"""nbgrader's cell vocabulary: what a cell's ``metadata["nbgrader"]`` says, read and written in one place.

Modelled on ``nbgrader/utils.py``: a *solution* cell holds the student's answer (``### BEGIN SOLUTION``
regions are cleared on release), a *grade* cell is worth points, a *test* cell is a grade cell that is
not a solution (autograded tests: the kit's ``grade("name")`` calls), a *locked* cell is read-only. The
readers accept any cell-like dict (nbformat's ``NotebookNode`` or plain JSON) and never raise on odd
metadata: a cell whose ``nbgrader`` entry is not a dict has no role.

This module sits on the ground floor (it imports nothing of the kit) because the notebook writers
that author chapters and labs use it as well as the grader.
"""
from __future__ import annotations

import re

__all__ = ["SCHEMA_VERSION", "SOLUTION_MARKERS", "HIDDEN_TEST_MARKERS", "nbgrader_meta", "is_grade", "is_solution",
           "is_test", "is_locked", "is_code", "grade_id", "points", "strip_solution_markers", "solution_sources",
           "graded_functions", "graded_cells", "nbgrader_metadata"]

#: nbgrader's cell metadata schema the kit writes.
SCHEMA_VERSION = 3

#: The lines that delimit a solution region in an instructor notebook.
SOLUTION_MARKERS = ("### BEGIN SOLUTION", "### END SOLUTION")

#: The lines that delimit hidden tests in a test cell.
HIDDEN_TEST_MARKERS = ("### BEGIN HIDDEN TESTS", "### END HIDDEN TESTS")

_GRADE_CALL = re.compile(r"""grade\(\s*["']([A-Za-z_]\w*)["']""")


def nbgrader_meta(cell):
    """Return the cell's ``metadata["nbgrader"]`` dict (empty when absent or malformed).

    Parameters
    ----------
    cell : dict
        A notebook cell.

    Returns
    -------
    dict
        The nbgrader metadata, never ``None``.

    Examples
    --------
    >>> nbgrader_meta({"metadata": {"nbgrader": {"grade": True}}})
    {'grade': True}
    >>> nbgrader_meta({"metadata": {"nbgrader": "junk"}})
    {}
    """
    meta = cell.get("metadata") if isinstance(cell, dict) else None
    meta = meta.get("nbgrader") if isinstance(meta, dict) else None
    return meta if isinstance(meta, dict) else {}


def is_code(cell):
    """Return whether ``cell`` is a code cell.

    Parameters
    ----------
    cell : dict
        A notebook cell.

    Returns
    -------
    bool

    Examples
    --------
    >>> is_code({"cell_type": "code"}), is_code({"cell_type": "markdown"})
    (True, False)
    """
    return isinstance(cell, dict) and cell.get("cell_type") == "code"


def is_grade(cell):
    """Return whether nbgrader gives points for ``cell`` (``grade: true``).

    Parameters
    ----------
    cell : dict
        A notebook cell.

    Returns
    -------
    bool

    Examples
    --------
    >>> is_grade({"metadata": {"nbgrader": {"grade": True}}})
    True
    """
    return bool(nbgrader_meta(cell).get("grade"))


def is_solution(cell):
    """Return whether ``cell`` holds a student answer (``solution: true``).

    Parameters
    ----------
    cell : dict
        A notebook cell.

    Returns
    -------
    bool

    Examples
    --------
    >>> is_solution({"metadata": {"nbgrader": {"solution": True}}}), is_solution({})
    (True, False)
    """
    return bool(nbgrader_meta(cell).get("solution"))


def is_test(cell):
    """Return whether ``cell`` is an autograded test: a grade cell that is not a solution.

    Parameters
    ----------
    cell : dict
        A notebook cell.

    Returns
    -------
    bool
        nbgrader's ``is_grade(cell) and not is_solution(cell)``; the kit skips these cells when it
        executes a submission (their ``grade()`` calls are the checks it runs itself).

    Examples
    --------
    >>> is_test({"metadata": {"nbgrader": {"grade": True, "solution": False}}})
    True
    >>> is_test({"metadata": {"nbgrader": {"grade": True, "solution": True}}})
    False
    """
    return is_grade(cell) and not is_solution(cell)


def is_locked(cell):
    """Return whether ``cell`` is read-only for students (locked, or a test cell as nbgrader treats it).

    Parameters
    ----------
    cell : dict
        A notebook cell.

    Returns
    -------
    bool

    Examples
    --------
    >>> is_locked({"metadata": {"nbgrader": {"locked": True}}})
    True
    >>> is_locked({"metadata": {"nbgrader": {"solution": True}}})
    False
    """
    if is_solution(cell):
        return False
    return is_test(cell) or bool(nbgrader_meta(cell).get("locked"))


def grade_id(cell):
    """Return the cell's nbgrader id, or ``None``.

    Parameters
    ----------
    cell : dict
        A notebook cell.

    Returns
    -------
    str or None

    Examples
    --------
    >>> grade_id({"metadata": {"nbgrader": {"grade_id": "poles"}}}), grade_id({})
    ('poles', None)
    """
    return nbgrader_meta(cell).get("grade_id")


def points(cell):
    """Return what a grade cell is worth (0 for any other cell).

    Parameters
    ----------
    cell : dict
        A notebook cell.

    Returns
    -------
    float

    Raises
    ------
    ValueError
        When a grade cell's ``points`` is not a number.

    Examples
    --------
    >>> points({"metadata": {"nbgrader": {"grade": True, "points": 3}}})
    3.0
    """
    if not is_grade(cell):
        return 0.0
    value = nbgrader_meta(cell).get("points", 0)
    try:
        return float(value)
    except (TypeError, ValueError):
        raise ValueError(f"cell {grade_id(cell)!r}: points must be a number, not {value!r}") from None


def strip_solution_markers(source):
    """Return ``source`` without its ``### BEGIN/END SOLUTION`` lines (the instructor's answer remains).

    Parameters
    ----------
    source : str
        A solution cell's text.

    Returns
    -------
    str

    Examples
    --------
    >>> strip_solution_markers("def f():\\n    ### BEGIN SOLUTION\\n    return 1\\n    ### END SOLUTION")
    'def f():\\n    return 1'
    """
    return "\n".join(line for line in source.split("\n") if line.strip() not in SOLUTION_MARKERS)


def _source(cell):
    src = cell.get("source", "")
    return "".join(str(s) for s in src) if isinstance(src, list) else str(src)


def solution_sources(nb):
    """Return ``{grade_id: answer}`` of a notebook's solution code cells, markers removed.

    Parameters
    ----------
    nb : dict
        An instructor notebook.

    Returns
    -------
    dict
        The instructor's answer for each solution cell, in notebook order.

    Examples
    --------
    >>> cell = {"cell_type": "code", "source": "### BEGIN SOLUTION\\nx = 1\\n### END SOLUTION",
    ...         "metadata": {"nbgrader": {"solution": True, "grade_id": "x"}}}
    >>> solution_sources({"cells": [cell]})
    {'x': 'x = 1'}
    """
    return {grade_id(c): strip_solution_markers(_source(c)) for c in nb.get("cells", [])
            if is_code(c) and is_solution(c)}


def graded_functions(source):
    """Return the function names a test cell grades (its ``grade("name")`` calls), sorted.

    Parameters
    ----------
    source : str
        A test cell's text.

    Returns
    -------
    list of str

    Examples
    --------
    >>> graded_functions("grade('poles')\\ngrade(\\"dc_gain\\")")
    ['dc_gain', 'poles']
    """
    return sorted(set(_GRADE_CALL.findall(source)))


def graded_cells(nb):
    """Return ``[(grade_id, points, [function names])]`` of a notebook's test code cells.

    Parameters
    ----------
    nb : dict
        An instructor (or released) notebook.

    Returns
    -------
    list of tuple
        One entry per test cell, in notebook order; the names come from :func:`graded_functions`.

    Examples
    --------
    >>> cell = {"cell_type": "code", "source": "grade('f')",
    ...         "metadata": {"nbgrader": {"grade": True, "points": 2, "grade_id": "t"}}}
    >>> graded_cells({"cells": [cell]})
    [('t', 2.0, ['f'])]
    """
    return [(grade_id(c) or "?", points(c), graded_functions(_source(c))) for c in nb.get("cells", [])
            if is_code(c) and is_test(c)]


def nbgrader_metadata(grade_id, *, grade=False, solution=False, locked=False, points=None):
    """Return the ``metadata`` entry that gives a cell its nbgrader role (the writers' one source).

    Parameters
    ----------
    grade_id : str
        nbgrader id of the cell.
    grade : bool, optional
        Worth points.
    solution : bool, optional
        Holds a student answer.
    locked : bool, optional
        Read-only for students.
    points : int or float, optional
        What a grade cell is worth.

    Returns
    -------
    dict
        ``{"nbgrader": {...}}`` in nbgrader's schema version 3.

    Examples
    --------
    >>> cell = {"cell_type": "code", "metadata": nbgrader_metadata("t", grade=True, locked=True, points=2)}
    >>> is_test(cell), is_locked(cell), points(cell)
    (True, True, 2.0)
    """
    meta = {"grade": grade, "grade_id": grade_id, "locked": locked, "schema_version": SCHEMA_VERSION,
            "solution": solution, "task": False}
    if points is not None:
        meta["points"] = points
    return {"nbgrader": meta}
