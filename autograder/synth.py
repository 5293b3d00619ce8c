"""Synthetic submissions made from a lab's release, its solution and its mutants (the one implementation).

A submission starts as the released student notebook; :func:`fill` puts the instructor's code
into some of its solution cells (matched by nbgrader ``grade_id``), :func:`append` adds cells
(a mutant, a hostile snippet), and :func:`to_bytes` serialises it like Jupyter would. A *mutant*
(:func:`read_mutant`) is a wrong version of one graded function, one file in
``autograder/mutants/<lab>/``. Tests, the benchmark and the hostile corpus use
:func:`standard_variants`; ``course demo`` and the kit-under-/tmp test use :func:`sample_class`.
"""
from __future__ import annotations

import ast
import copy
import random
import re
from pathlib import Path

import nbformat

from course import nbcells
from course.layout import CourseLayout

__all__ = ["Alternative", "read_alternative", "Mutant", "read_mutant", "read_mutants", "load_lab", "solution_cells", "fill", "append",
           "insert_after_definition", "to_bytes", "standard_variants", "sample_class", "write_sample_class"]


class Mutant:
    """A wrong version of a graded function (one file in ``autograder/mutants/<lab>/``).

    Parameters
    ----------
    path : str or Path
        The mutant's file.
    summary : str
        First line of its docstring: what the student got wrong.
    mutates : str
        Name of the function it redefines.
    source : str
        The file's text (a code cell added to a submission).

    Examples
    --------
    >>> Mutant("m/sign.py", "Wrong sign.", "gain", "def gain(): return -1").name
    'sign'
    """

    def __init__(self, path, summary, mutates, source):
        self.path, self.summary, self.mutates, self.source = Path(path), summary, mutates, source

    @property
    def name(self):
        """The file's stem."""
        return self.path.stem


def read_mutant(path):
    """Read a mutant file: a module docstring, ``MUTATES = "name"`` and the replacement definition.

    Parameters
    ----------
    path : str or Path
        A ``.py`` file of ``autograder/mutants/<lab>/``.

    Returns
    -------
    Mutant

    Raises
    ------
    ValueError
        When the docstring or ``MUTATES`` is missing, or no function of that name is defined.
    SyntaxError
        When the file is not Python.

    Examples
    --------
    >>> import tempfile
    >>> path = Path(tempfile.mkdtemp()) / "sign.py"
    >>> _ = path.write_text('"Mutant: wrong sign."\\nMUTATES = "gain"\\ndef gain():\\n    return -1\\n')
    >>> m = read_mutant(path); m.name, m.mutates, m.summary
    ('sign', 'gain', 'Mutant: wrong sign.')
    """
    summary, names, source = _read_replacement(path, "MUTATES", "mutant")
    return Mutant(path, summary, names[0], source)


class Alternative:
    """A correct version of graded functions (one file in ``autograder/alternatives/<lab>/``).

    A student may solve a task another way than the reference solution (another library, a closed
    form instead of a search, another return container the lab text allows); such a version must
    score full marks, and ``course check`` proves it does.

    Parameters
    ----------
    path : str or Path
    summary : str
        First line of its docstring: what the student did differently.
    replaces : sequence of str
        Names of the functions it redefines.
    source : str

    Examples
    --------
    >>> Alternative("a/closed_form.py", "Closed form.", ["gain"], "def gain(): return 1").replaces
    ('gain',)
    """

    def __init__(self, path, summary, replaces, source):
        self.path, self.summary, self.replaces, self.source = Path(path), summary, tuple(replaces), source

    @property
    def name(self):
        """The file's stem."""
        return self.path.stem


def read_alternative(path):
    """Read an alternative: a module docstring, ``ALTERNATIVE = "name"`` (or a tuple of names), the definitions.

    Parameters
    ----------
    path : str or Path
        A file ``autograder/alternatives/<lab>/<name>.py``.

    Returns
    -------
    Alternative

    Raises
    ------
    ValueError
        When the docstring or ``ALTERNATIVE`` is missing, or a named function is not defined.

    Examples
    --------
    >>> import tempfile
    >>> p = Path(tempfile.mkdtemp()) / "closed_form.py"
    >>> _ = p.write_text('"Closed form instead of a search."\\nALTERNATIVE = "f"\\ndef f():\\n    return 1\\n')
    >>> read_alternative(p).replaces
    ('f',)
    """
    summary, names, source = _read_replacement(path, "ALTERNATIVE", "alternative")
    return Alternative(path, summary, names, source)


def _read_replacement(path, marker, kind):
    """``(summary line, function names, source)`` of a mutant (``MUTATES``) or alternative (``ALTERNATIVE``) file."""
    path = Path(path)
    source = path.read_text(encoding="utf-8")
    tree = ast.parse(source, filename=str(path))
    summary = ast.get_docstring(tree)
    if not summary:
        what = "got wrong" if kind == "mutant" else "did differently"
        raise ValueError(f"{path.name}: a{'n' if kind[0] in 'aeiou' else ''} {kind} starts with a docstring "
                         f"saying what the student {what}")
    names = None
    for node in tree.body:
        if isinstance(node, ast.Assign) and any(isinstance(t, ast.Name) and t.id == marker for t in node.targets):
            if isinstance(node.value, ast.Constant) and isinstance(node.value.value, str):
                names = (node.value.value,)
            elif isinstance(node.value, (ast.Tuple, ast.List)) and node.value.elts and all(
                    isinstance(e, ast.Constant) and isinstance(e.value, str) for e in node.value.elts):
                names = tuple(e.value for e in node.value.elts)
    if not names:
        raise ValueError(f'{path.name}: {marker} = "function_name" is missing')
    defined = {n.name for n in tree.body if isinstance(n, ast.FunctionDef)}
    for name in names:
        if name not in defined:
            raise ValueError(f"{path.name}: defines no function {name!r}")
    return summary.splitlines()[0], names, source


def read_mutants(root, lab):
    """Return a lab's readable mutants in file-name order (a malformed file is left out).

    ``course check`` reports malformed mutant files; synthetic classes simply do without them.

    Parameters
    ----------
    root : str or Path
        Course folder.
    lab : str
        The lab's folder name.

    Returns
    -------
    list of Mutant

    Examples
    --------
    >>> read_mutants("/nonexistent", "lab1")
    []
    """
    out = []
    for path in CourseLayout(root).mutant_files(lab):
        try:
            out.append(read_mutant(path))
        except (ValueError, SyntaxError):
            continue
    return out


def load_lab(root, lab):
    """Return ``(released_nb, solution_nb)`` of a lab (``labs/<lab>`` and ``solutions/<lab>``).

    Parameters
    ----------
    root : str or Path
        Course folder.
    lab : str
        The lab's folder name.

    Returns
    -------
    tuple of nbformat.NotebookNode

    Raises
    ------
    FileNotFoundError
        When the lab has no instructor notebook or no release.
    """
    layout = CourseLayout(root)
    sol = layout.solution_notebook(lab)
    if sol is None:
        raise FileNotFoundError(f"no instructor notebook in {layout.solutions / lab}")
    return nbformat.read(layout.released_notebook(lab), as_version=4), nbformat.read(sol, as_version=4)


def solution_cells(solution_nb):
    """Return ``{grade_id: source without the solution markers}`` of the instructor's solution cells.

    Parameters
    ----------
    solution_nb : nbformat.NotebookNode

    Returns
    -------
    dict
        See :func:`course.nbcells.solution_sources`.
    """
    return nbcells.solution_sources(solution_nb)


def fill(released_nb, solution_nb, grade_ids=None):
    """Return a copy of the released notebook with solution cells filled by the instructor's code.

    Parameters
    ----------
    released_nb, solution_nb : nbformat.NotebookNode
    grade_ids : iterable of str, optional
        Cells to fill (default: all solution cells).

    Returns
    -------
    nbformat.NotebookNode
        A new notebook; the inputs are not modified.

    Examples
    --------
    >>> from course.notebook_authoring import solution as sol
    >>> src = nbformat.v4.new_notebook(cells=[sol("x = 1\\n### BEGIN SOLUTION\\ny = 2\\n### END SOLUTION", "a")])
    >>> rel = copy.deepcopy(src); rel.cells[0].source = "x = 1\\nraise NotImplementedError()"
    >>> fill(rel, src).cells[0].source
    'x = 1\\ny = 2'
    """
    nb = copy.deepcopy(released_nb)
    sources = solution_cells(solution_nb)
    wanted = set(sources) if grade_ids is None else set(grade_ids)
    for cell in nb.cells:
        gid = nbcells.grade_id(cell)
        if cell.cell_type == "code" and gid in wanted and gid in sources:
            cell.source = sources[gid]
    return nb


def append(nb, *sources):
    """Return a copy of ``nb`` with code cells appended.

    Parameters
    ----------
    nb : nbformat.NotebookNode
    *sources : str
        Code of the cells, in order.

    Returns
    -------
    nbformat.NotebookNode
    """
    nb = copy.deepcopy(nb)
    for src in sources:
        nb.cells.append(nbformat.v4.new_code_cell(src))
    return nb


def insert_after_definition(nb, source, function):
    """Return a copy of ``nb`` with a code cell inserted right after the cell defining ``function``.

    Graders that run test cells in notebook order (nbgrader) then see the replacement too.

    Parameters
    ----------
    nb : nbformat.NotebookNode
    source : str
        Code of the new cell.
    function : str
        Name of the function whose defining cell it follows (appended when none defines it).

    Returns
    -------
    nbformat.NotebookNode
    """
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
    """Serialise a notebook as Jupyter does.

    Parameters
    ----------
    nb : nbformat.NotebookNode

    Returns
    -------
    bytes
    """
    return (nbformat.writes(nb) + "\n").encode("utf-8")


def standard_variants(root, lab, count=40):
    """Return ``[(name, kind, notebook bytes)]``: correct, partial, wrong (one mutant each) and broken work.

    Parameters
    ----------
    root : Path
    lab : str
    count : int, optional
        Number of submissions, cycling through the four kinds.

    Returns
    -------
    list of tuple
    """
    released, solution = load_lab(root, lab)
    ids = list(solution_cells(solution))
    mutants = read_mutants(root, lab)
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
                if cell.cell_type == "code" and nbcells.grade_id(cell) in ids and broken_first:
                    cell.source = cell.source + "\n    return (  # unfinished edit\n"
                    broken_first = False
            nb = append(nb, "raise RuntimeError('a half-finished experiment')")
        out.append((f"s{i:03d}-{kind}", kind, to_bytes(nb)))
    return out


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
        The course folder (with ``solutions/<lab>``, ``labs/<lab>`` and the mutants).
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
    >>> _ = (mutants / "off_by_one.py").write_text('"Mutant: returns 2."\\nMUTATES = "f"\\n\\ndef f():\\n    return 2\\n')
    >>> students = sample_class("labX", kit, size=9)
    >>> len(students), students["ada_full"][0], students["student_01 (off_by_one)"][0]
    (9, 'full marks', 'mistake: Mutant: returns 2.')
    """
    released, solution = load_lab(root, lab)
    rng = random.Random(f"sample-class/{lab}")
    gids = list(solution_cells(solution))

    full = fill(released, solution)
    students = {
        "ada_full": ("full marks", to_bytes(full)),
        "ben half": ("partial: first half of the functions", to_bytes(fill(released, solution, gids[: len(gids) // 2]))),
        "chloé": ("partial: all but the last function", to_bytes(fill(released, solution, gids[:-1]))),
        "dmitri_untouched": ("untouched release", to_bytes(released)),
        "o'brien_empty": ("broken: empty file", b""),
        "李华": ("broken: truncated JSON", to_bytes(full)[: len(to_bytes(full)) // 3]),
        "$(whoami)": ("broken: random bytes", bytes(rng.randrange(256) for _ in range(2048))),
        "no cells": ("broken: a notebook with no cells", to_bytes(nbformat.v4.new_notebook())),
    }
    mutants = read_mutants(root, lab)
    rng.shuffle(mutants)
    for i, mutant in enumerate(mutants[: max(0, size - len(students))]):
        students[f"student_{i + 1:02d} ({mutant.name})"] = (f"mistake: {mutant.summary}",
                                                           to_bytes(append(full, mutant.source)))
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
        The course folder.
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
