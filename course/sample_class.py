"""A synthetic class of submissions for a lab, built from its solution, its release and its mutants.

``course demo`` grades such a class for every lab, so an instructor sees the whole workflow (and
what the grader does with full, partial, mistaken and broken work) before the first real submission.
"""
from __future__ import annotations

import ast
import copy
import random
import re
from pathlib import Path

import nbformat

__all__ = ["ROOT", "fill_in", "mutant_sources", "sample_class", "write_sample_class"]

ROOT = Path(__file__).resolve().parents[1]
_MARKER = re.compile(r"^\s*### (BEGIN|END) SOLUTION\s*$")


def _strip_markers(source):
    return "\n".join(line for line in source.splitlines() if not _MARKER.match(line))


def _grade_id(cell):
    return cell.get("metadata", {}).get("nbgrader", {}).get("grade_id")


def _is_solution(cell):
    return cell.cell_type == "code" and cell.get("metadata", {}).get("nbgrader", {}).get("solution", False)


def fill_in(released, solution, grade_ids=None):
    """Return the released notebook with some solution cells answered as the solution answers them.

    Parameters
    ----------
    released : nbformat.NotebookNode
        The student notebook (stubs in the solution cells).
    solution : nbformat.NotebookNode
        The instructor notebook.
    grade_ids : iterable of str, optional
        Which solution cells to fill in; all of them by default.

    Returns
    -------
    nbformat.NotebookNode
        A new notebook; the inputs are not modified.

    Examples
    --------
    >>> from course.notebook_authoring import solution as sol
    >>> src = nbformat.v4.new_notebook(cells=[sol("x = 1\\n### BEGIN SOLUTION\\ny = 2\\n### END SOLUTION", "a")])
    >>> rel = copy.deepcopy(src); rel.cells[0].source = "x = 1\\nraise NotImplementedError()"
    >>> fill_in(rel, src).cells[0].source
    'x = 1\\ny = 2'
    """
    answers = {_grade_id(c): _strip_markers(c.source) for c in solution.cells if _is_solution(c)}
    wanted = set(answers) if grade_ids is None else set(grade_ids)
    nb = copy.deepcopy(released)
    for cell in nb.cells:
        gid = _grade_id(cell)
        if _is_solution(cell) and gid in wanted and gid in answers:
            cell.source = answers[gid]
    return nb


def mutant_sources(lab, root=None):
    """Return ``[(name, mutated function, one-line description, source)]`` for a lab's mutants.

    Parameters
    ----------
    lab : str
        The lab's folder name, for example ``"lab1"``.
    root : path-like, optional
        The kit's root folder.

    Returns
    -------
    list of tuple
        One ``(file stem, MUTATES value or None, first docstring line, file text)`` per
        ``autograder/mutants/<lab>/*.py`` file, in file-name order (files starting with ``_`` skipped).

    Examples
    --------
    >>> import tempfile
    >>> kit = Path(tempfile.mkdtemp()); folder = kit / "autograder/mutants/labX"; folder.mkdir(parents=True)
    >>> _ = (folder / "sign.py").write_text("'''Mutant: wrong sign.'''\\nMUTATES = 'gain'\\n")
    >>> [m[:3] for m in mutant_sources("labX", kit)]
    [('sign', 'gain', 'Mutant: wrong sign.')]
    """
    folder = Path(root or ROOT) / "autograder" / "mutants" / lab
    found = []
    for path in sorted(folder.glob("*.py")):
        if path.name.startswith("_"):
            continue
        source = path.read_text(encoding="utf-8")
        tree = ast.parse(source)
        doc = (ast.get_docstring(tree) or path.stem).strip().splitlines()[0]
        target = next((node.value.value for node in tree.body if isinstance(node, ast.Assign)
                       and any(getattr(t, "id", None) == "MUTATES" for t in node.targets)
                       and isinstance(node.value, ast.Constant)), None)
        found.append((path.stem, target, doc, source))
    return found


def sample_class(lab, root=None, size=12):
    """Return ``{student_id: (kind, notebook bytes)}`` for a synthetic class of ``size`` students.

    The class always holds: one full-marks submission, partial work, typical mistakes (the lab's
    mutants), the untouched release, and broken files (empty, truncated JSON, random bytes, no cells).
    Ids include spaces, quotes and non-Latin letters, because real ones do.

    Parameters
    ----------
    lab : str
        For example ``"lab1"``.
    root : path-like, optional
        The kit's root folder (with ``solutions/<lab>``, ``labs/<lab>`` and the mutants).
    size : int
        Number of students (at least 8); mutants fill the places beyond the eight fixed ones,
        as far as there are mutants.

    Returns
    -------
    dict
        Student id to ``(description of the submission, the .ipynb file's bytes)``; the
        choice of mutants and the random bytes are seeded by the lab's name.

    Examples
    --------
    A kit with a one-function lab and one mutant, made on the spot:

    >>> import tempfile
    >>> from course.notebook_authoring import solution as sol, write_notebook
    >>> kit = Path(tempfile.mkdtemp())
    >>> _ = write_notebook(kit / "solutions/labX/labX.ipynb",
    ...                    [sol("def f():\\n    ### BEGIN SOLUTION\\n    return 1\\n    ### END SOLUTION", "f")])
    >>> _ = write_notebook(kit / "labs/labX/labX.ipynb", [sol("def f():\\n    raise NotImplementedError()", "f")])
    >>> mutants = kit / "autograder/mutants/labX"; mutants.mkdir(parents=True)
    >>> _ = (mutants / "off_by_one.py").write_text("'''Mutant: returns 2.'''\\nMUTATES = 'f'\\n\\ndef f():\\n    return 2\\n")
    >>> students = sample_class("labX", kit, size=9)
    >>> len(students), students["ada_full"][0], students["student_01 (off_by_one)"][0]
    (9, 'full marks', 'mistake: Mutant: returns 2.')
    """
    root = Path(root or ROOT)
    solution = nbformat.read(root / "solutions" / lab / f"{lab}.ipynb", as_version=4)
    released = nbformat.read(root / "labs" / lab / f"{lab}.ipynb", as_version=4)
    rng = random.Random(f"sample-class/{lab}")
    gids = [_grade_id(c) for c in solution.cells if _is_solution(c)]

    def dump(nb):
        return nbformat.writes(nb).encode("utf-8")

    full = fill_in(released, solution)
    students = {
        "ada_full": ("full marks", dump(full)),
        "ben half": ("partial: first half of the functions", dump(fill_in(released, solution, gids[: len(gids) // 2]))),
        "chloé": ("partial: all but the last function", dump(fill_in(released, solution, gids[:-1]))),
        "dmitri_untouched": ("untouched release", dump(released)),
        "o'brien_empty": ("broken: empty file", b""),
        "李华": ("broken: truncated JSON", dump(full)[: len(dump(full)) // 3]),
        "$(whoami)": ("broken: random bytes", bytes(rng.randrange(256) for _ in range(2048))),
        "no cells": ("broken: a notebook with no cells", dump(nbformat.v4.new_notebook())),
    }
    mutants = mutant_sources(lab, root)
    rng.shuffle(mutants)
    for i, (name, _, doc, source) in enumerate(mutants[: max(0, size - len(students))]):
        nb = copy.deepcopy(full)
        nb.cells.append(nbformat.v4.new_code_cell(source))
        students[f"student_{i + 1:02d} ({name})"] = (f"mistake: {doc}", dump(nb))
    return students


def write_sample_class(lab, out_dir, root=None, size=12):
    """Write a sample class in nbgrader's layout ``<out>/<student_id>/<lab>/<lab>.ipynb``.

    Parameters
    ----------
    lab : str
        For example ``"lab1"``.
    out_dir : path-like
        Folder that receives one sub-folder per student.
    root : path-like, optional
        The kit's root folder.
    size : int
        Number of students, as for :func:`sample_class`.

    Returns
    -------
    dict
        ``{student_id: kind}``.

    Examples
    --------

    >>> import tempfile
    >>> from course.notebook_authoring import solution as sol, write_notebook
    >>> kit = Path(tempfile.mkdtemp())
    >>> _ = write_notebook(kit / "solutions/labX/labX.ipynb",
    ...                    [sol("def f():\\n    ### BEGIN SOLUTION\\n    return 1\\n    ### END SOLUTION", "f")])
    >>> _ = write_notebook(kit / "labs/labX/labX.ipynb", [sol("def f():\\n    raise NotImplementedError()", "f")])
    >>> mutants = kit / "autograder/mutants/labX"; mutants.mkdir(parents=True)
    >>> _ = (mutants / "off_by_one.py").write_text("'''Mutant: returns 2.'''\\nMUTATES = 'f'\\n\\ndef f():\\n    return 2\\n")
    >>> kinds = write_sample_class("labX", kit / "submitted", kit, size=8)
    >>> (kit / "submitted" / "ada_full" / "labX" / "labX.ipynb").exists(), kinds["no cells"]
    (True, 'broken: a notebook with no cells')
    """
    out = Path(out_dir)
    kinds = {}
    for sid, (kind, data) in sample_class(lab, root, size).items():
        path = out / sid / lab / f"{lab}.ipynb"
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_bytes(data)
        kinds[sid] = kind
    return kinds
