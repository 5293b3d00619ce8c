"""Write notebooks with nbgrader cell metadata from Python (used to author chapters and labs).

The notebooks in ``chapters/`` and ``solutions/`` are the sources of truth; this module only saves
typing the metadata nbgrader expects when a notebook is first written or regenerated.
"""
from __future__ import annotations

import textwrap
from pathlib import Path

import nbformat

from course.nbcells import nbgrader_metadata as _nbgrader

__all__ = ["markdown", "code", "solution", "tests", "locked_code", "write_notebook"]


def _dedent(src):
    return textwrap.dedent(src).strip("\n")


def markdown(src, grade_id=None):
    """Return a markdown cell; with ``grade_id`` it is locked (students cannot edit it).

    Parameters
    ----------
    src : str
        Markdown text (dedented).
    grade_id : str, optional
        nbgrader id; when given the cell is marked read-only.

    Returns
    -------
    nbformat.NotebookNode

    Examples
    --------
    >>> markdown("# Title").cell_type
    'markdown'
    """
    cell = nbformat.v4.new_markdown_cell(_dedent(src))
    if grade_id:
        cell.metadata.update(_nbgrader(grade_id, locked=True))
    return cell


def code(src):
    """Return a plain code cell (no nbgrader role).

    Parameters
    ----------
    src : str
        Python source; common indentation and surrounding blank lines are removed.

    Returns
    -------
    nbformat.NotebookNode
        A code cell without outputs.

    Examples
    --------
    >>> code("x = 1").source
    'x = 1'
    """
    return nbformat.v4.new_code_cell(_dedent(src))


def locked_code(src, grade_id):
    """Return a read-only code cell (set-up code students should not change).

    Parameters
    ----------
    src : str
        Python source (dedented).
    grade_id : str
        nbgrader id of the cell.

    Returns
    -------
    nbformat.NotebookNode
        A code cell whose nbgrader metadata marks it locked, neither graded nor a solution.

    Examples
    --------
    >>> meta = locked_code("import numpy as np", "setup").metadata["nbgrader"]
    >>> meta["locked"], meta["grade"], meta["grade_id"]
    (True, False, 'setup')
    """
    cell = nbformat.v4.new_code_cell(_dedent(src))
    cell.metadata.update(_nbgrader(grade_id, locked=True))
    return cell


def solution(src, grade_id):
    """Return an nbgrader solution cell; ``### BEGIN SOLUTION``/``### END SOLUTION`` regions are cleared on release.

    Parameters
    ----------
    src : str
        Python source with the solution regions marked (dedented).
    grade_id : str
        nbgrader id of the cell.

    Returns
    -------
    nbformat.NotebookNode
        A code cell marked as a solution (not graded, not locked).

    Examples
    --------
    >>> c = solution("def f():\\n    ### BEGIN SOLUTION\\n    return 1\\n    ### END SOLUTION", "f")
    >>> c.metadata["nbgrader"]["solution"]
    True
    """
    cell = nbformat.v4.new_code_cell(_dedent(src))
    cell.metadata.update(_nbgrader(grade_id, solution=True))
    return cell


def tests(src, grade_id, points):
    """Return an nbgrader autograded test cell worth ``points``.

    Parameters
    ----------
    src : str
        The test code (dedented); hidden tests sit between ``### BEGIN HIDDEN TESTS`` and
        ``### END HIDDEN TESTS``.
    grade_id : str
        nbgrader id of the cell.
    points : int or float
        What the cell is worth.

    Returns
    -------
    nbformat.NotebookNode
        A locked, graded code cell.

    Examples
    --------
    >>> tests("points = grade('f')\\npoints", "test_f", 3).metadata["nbgrader"]["points"]
    3
    """
    cell = nbformat.v4.new_code_cell(_dedent(src))
    cell.metadata.update(_nbgrader(grade_id, grade=True, locked=True, points=points))
    return cell


def write_notebook(path, cells, title=None):
    """Save ``cells`` as an nbformat-4 notebook with the Python 3 kernel, without outputs.

    Parameters
    ----------
    path : str or Path
        Destination ``.ipynb``; parent folders are created.
    cells : list of nbformat.NotebookNode
        The cells, in order; each gets a stable id ``cell-NNN``.
    title : str, optional
        Stored in the notebook metadata.

    Returns
    -------
    pathlib.Path
        The file written.

    Examples
    --------
    >>> import tempfile
    >>> path = write_notebook(Path(tempfile.mkdtemp()) / "nb" / "demo.ipynb", [markdown("# Demo"), code("1 + 1")])
    >>> nb = nbformat.read(path, as_version=4)
    >>> [c.id for c in nb.cells], nb.cells[1].outputs
    (['cell-000', 'cell-001'], [])
    """
    nb = nbformat.v4.new_notebook()
    nb.cells = list(cells)
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3 (ipykernel)", "language": "python"}
    nb.metadata["language_info"] = {"name": "python"}
    if title:
        nb.metadata["title"] = title
    for i, cell in enumerate(nb.cells):
        cell["id"] = f"cell-{i:03d}"  # stable ids keep diffs and release output deterministic
        if cell.cell_type == "code":
            cell.outputs = []
            cell.execution_count = None
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    nbformat.validate(nb)
    nbformat.write(nb, path)
    return path
