"""Synthetic submissions made from a released lab (for tests, the benchmark and the hostile corpus).

A submission starts as the released student notebook; :func:`fill` puts the instructor's code
into some of its solution cells (matched by nbgrader ``grade_id``), :func:`append` adds cells
(a mutant, a hostile snippet), and :func:`to_bytes` serialises it like Jupyter would.
"""
from __future__ import annotations

import copy
from pathlib import Path

import nbformat

from autograder import course_check

__all__ = ["load_lab", "solution_cells", "fill", "append", "insert_after_definition", "to_bytes",
           "standard_variants"]

_MARKERS = ("### BEGIN SOLUTION", "### END SOLUTION")


def load_lab(root, lab):
    """Return ``(released_nb, solution_nb)`` of a lab (``labs/<lab>`` and ``solutions/<lab>``)."""
    root = Path(root)
    name = f"{lab}.ipynb"
    sol = root / "solutions" / lab / name
    if not sol.is_file():
        sol = sorted((root / "solutions" / lab).glob("*.ipynb"))[0]
    released = root / "labs" / lab / sol.name
    return nbformat.read(released, as_version=4), nbformat.read(sol, as_version=4)


def _grade_id(cell):
    return (cell.get("metadata", {}).get("nbgrader") or {}).get("grade_id")


def solution_cells(solution_nb):
    """``{grade_id: source without the solution markers}`` of the instructor's solution cells."""
    out = {}
    for cell in solution_nb.cells:
        meta = cell.get("metadata", {}).get("nbgrader") or {}
        if cell.cell_type == "code" and meta.get("solution"):
            lines = [ln for ln in cell.source.split("\n") if ln.strip() not in _MARKERS]
            out[meta.get("grade_id")] = "\n".join(lines)
    return out


def fill(released_nb, solution_nb, grade_ids=None):
    """Return a copy of the released notebook with solution cells filled by the instructor's code.

    Parameters
    ----------
    released_nb, solution_nb : NotebookNode
    grade_ids : iterable of str, optional
        Cells to fill (default: all solution cells).
    """
    nb = copy.deepcopy(released_nb)
    sources = solution_cells(solution_nb)
    wanted = set(sources) if grade_ids is None else set(grade_ids)
    for cell in nb.cells:
        gid = _grade_id(cell)
        if cell.cell_type == "code" and gid in wanted and gid in sources:
            cell.source = sources[gid]
    return nb


def append(nb, *sources):
    """Return a copy of ``nb`` with code cells appended."""
    nb = copy.deepcopy(nb)
    for src in sources:
        nb.cells.append(nbformat.v4.new_code_cell(src))
    return nb


def insert_after_definition(nb, source, function):
    """Return a copy of ``nb`` with a code cell inserted right after the cell defining ``function``.

    Graders that run test cells in notebook order (nbgrader) then see the replacement too.
    """
    import re

    nb = copy.deepcopy(nb)
    pattern = re.compile(rf"^\s*def\s+{re.escape(function)}\s*\(", re.M)
    index = next((i for i, c in enumerate(nb.cells) if c.cell_type == "code" and pattern.search(c.source)), None)
    cell = nbformat.v4.new_code_cell(source)
    if index is None:
        nb.cells.append(cell)
    else:
        nb.cells.insert(index + 1, cell)
    return nb


def to_bytes(nb):
    """Serialise a notebook as Jupyter does."""
    return (nbformat.writes(nb) + "\n").encode("utf-8")


def standard_variants(root, lab, count=40):
    """Return ``[(name, kind, notebook bytes)]``: correct, partial, wrong (one mutant each) and broken work.

    Parameters
    ----------
    root : Path
    lab : str
    count : int, optional
        Number of submissions, cycling through the four kinds.
    """
    released, solution = load_lab(root, lab)
    ids = list(solution_cells(solution))
    mutants = []
    mdir = Path(root) / "autograder" / "mutants" / lab
    for path in sorted(mdir.glob("*.py")) if mdir.is_dir() else []:
        try:
            mutants.append(course_check.read_mutant(path))
        except (ValueError, SyntaxError):
            continue
    full = fill(released, solution)
    out = []
    for i in range(count):
        kind = ("correct", "partial", "wrong", "broken")[i % 4]
        if kind == "correct":
            nb = full
        elif kind == "partial":
            keep = ids[: max(1, len(ids) // 2)] if len(ids) > 1 else []
            nb = fill(released, solution, keep)
        elif kind == "wrong":
            m = mutants[(i // 4) % len(mutants)] if mutants else None
            nb = insert_after_definition(full, m.source, m.mutates) if m else released
        else:
            nb = fill(released, solution)
            broken_first = True
            for cell in nb.cells:
                if cell.cell_type == "code" and _grade_id(cell) in ids and broken_first:
                    cell.source = cell.source + "\n    return (  # unfinished edit\n"
                    broken_first = False
            nb = append(nb, "raise RuntimeError('a half-finished experiment')")
        out.append((f"s{i:03d}-{kind}", kind, to_bytes(nb)))
    return out
