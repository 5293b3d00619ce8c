"""Read a submitted notebook and pick out the student's code cells.

:func:`read_notebook` takes a path or bytes (old formats are upgraded to nbformat 4),
:func:`student_cells` skips nbgrader test cells, :func:`clean_source` turns IPython cell text into
plain Python.
"""
from __future__ import annotations

import json
import re
from pathlib import Path

from course import nbcells

__all__ = [
    "NotebookError",
    "read_notebook",
    "Node",
    "student_cells",
    "clean_source",
]


class NotebookError(ValueError):
    """The submission is not a usable notebook (empty, not JSON, no cells...)."""


def read_notebook(source):
    """Read a notebook from a path or bytes, upgrading old formats to nbformat 4.

    Parameters
    ----------
    source : str, Path or bytes

    Returns
    -------
    nbformat.NotebookNode

    Raises
    ------
    NotebookError
        With a message saying what is wrong (empty, not JSON, not a notebook, no code cells).
    """
    if isinstance(source, (bytes, bytearray)):
        data = bytes(source)
    else:
        try:
            data = Path(source).read_bytes()
        except OSError as exc:
            raise NotebookError(f"the notebook could not be read ({exc.strerror})") from None
    if not data.strip():
        raise NotebookError("the file is empty")
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError:
        raise NotebookError("the file is not text (not a notebook; was the right file submitted?)") from None
    try:
        raw = json.loads(text)
    except (ValueError, RecursionError) as exc:
        raise NotebookError(f"the file is not valid JSON ({str(exc)[:80]}); it may be truncated") from None
    if not isinstance(raw, dict) or "nbformat" not in raw:
        raise NotebookError("the file is JSON but not a Jupyter notebook (no 'nbformat' field)")
    if raw.get("nbformat") == 4 and isinstance(raw.get("cells"), list):
        # current format: take the structure as it is (schema validation costs more than grading a cell,
        # and importing nbformat's validator costs seconds), so it is read as plain JSON
        for cell in raw["cells"]:
            if isinstance(cell, dict) and isinstance(cell.get("source"), list):
                cell["source"] = "".join(str(s) for s in cell["source"])
        nb = Node.wrap(raw)
    else:
        # an old format, rare: nbformat upgrades it. Its validator would import a grammar it never
        # uses here (1.3 s of CPU, see course.startup); the sandbox's zygote does not import nbformat
        from course.startup import without_slow_imports

        with without_slow_imports():
            import nbformat
        try:
            nb = nbformat.reads(text, as_version=4)
        except Exception as exc:
            raise NotebookError(f"the notebook could not be read by nbformat ({type(exc).__name__})") from None
    cells = nb.get("cells")
    if not isinstance(cells, list):
        raise NotebookError("the notebook has no list of cells")
    if not any(isinstance(c, dict) and c.get("cell_type") == "code" for c in cells):
        raise NotebookError("the notebook has no code cells")
    return nb


class Node(dict):
    """A dict whose keys read as attributes, like nbformat's NotebookNode (without importing nbformat)."""

    def __getattr__(self, name):
        try:
            return self[name]
        except KeyError:
            raise AttributeError(name) from None

    def __setattr__(self, name, value):
        self[name] = value

    @classmethod
    def wrap(cls, value):
        if isinstance(value, dict):
            return cls((k, cls.wrap(v)) for k, v in value.items())
        if isinstance(value, list):
            return [cls.wrap(v) for v in value]
        return value


_is_test_cell = nbcells.is_test  # the old private name, kept for callers outside this module


def student_cells(nb):
    """Return ``[(index, source), ...]`` of the code cells to execute (nbgrader test cells skipped).

    Parameters
    ----------
    nb : nbformat.NotebookNode

    Returns
    -------
    list of (int, str)
    """
    out = []
    for i, cell in enumerate(nb.get("cells", [])):
        if not isinstance(cell, dict) or cell.get("cell_type") != "code" or nbcells.is_test(cell):
            continue
        src = cell.get("source", "")
        if isinstance(src, list):
            src = "".join(str(s) for s in src)
        out.append((i, str(src)))
    return out


_RUNNABLE_CELL_MAGICS = {"time", "timeit", "capture", "prun"}

_MAGIC_LINE = re.compile(r"^(\s*)([%!]|\w+\s*=\s*[%!])")


def clean_source(src):
    """Turn IPython cell text into plain Python: magics and shell lines become ``pass``.

    Parameters
    ----------
    src : str

    Returns
    -------
    str or None
        ``None`` when the whole cell is a non-Python cell magic (``%%bash``...).

    Examples
    --------
    >>> clean_source("%matplotlib inline\\nx = 1\\n!pip install foo")
    'pass\\nx = 1\\npass'
    >>> clean_source("%%bash\\necho hi") is None
    True
    """
    lines = src.split("\n")
    if lines and lines[0].lstrip().startswith("%%"):
        magic = lines[0].lstrip()[2:].split(None, 1)[0] if lines[0].lstrip()[2:].strip() else ""
        if magic not in _RUNNABLE_CELL_MAGICS:
            return None
        lines = lines[1:]
    out = []
    for line in lines:
        m = _MAGIC_LINE.match(line)
        out.append(f"{m.group(1)}pass" if m else line)
    return "\n".join(out)
