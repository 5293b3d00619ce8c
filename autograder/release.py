"""Release: student notebooks via ``nbgrader generate_assignment`` and the student bundle.

``labs/<lab>/`` is generated from ``solutions/<lab>/`` by nbgrader itself (solution regions become
a ``raise NotImplementedError`` stub, hidden-test blocks are removed), run in a scratch course
folder so the repository never holds nbgrader's database. The output is normalised (no outputs,
nbformat's stable JSON), so releasing twice gives byte-identical files.

The student bundle ``dist/student/`` holds the released labs, the chapters, ``course/``, ``sim/``
and the notebook side of the autograder with the *public* checks only: every function decorated
with ``@check(..., hidden=True)`` is removed from the check modules by an AST transform.
"""
from __future__ import annotations

import ast
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import nbformat

from course.layout import CourseLayout

__all__ = ["lab_names", "generate_lab", "public_checks_source", "release", "build_student_bundle",
           "ReleaseError"]

# kept importable under their old names; the one definition is course.layout.CourseLayout
STUDENT_AUTOGRADER_FILES = CourseLayout.STUDENT_AUTOGRADER_FILES
BUNDLE_TOP_FILES = CourseLayout.BUNDLE_TOP_FILES
INSTRUCTOR_ONLY = CourseLayout.INSTRUCTOR_ONLY_FILES
_IGNORE = shutil.ignore_patterns("__pycache__", "*.pyc", ".ipynb_checkpoints")


class ReleaseError(RuntimeError):
    """Release could not be completed (nbgrader failed, or a check module cannot be made public)."""


def lab_names(root):
    """Return the labs with an instructor notebook, in natural order (:meth:`course.layout.CourseLayout.lab_names`).

    Examples
    --------
    >>> lab_names("/nonexistent")
    []
    """
    return CourseLayout(root).lab_names()


def _nbgrader_command():
    exe = Path(sys.executable).with_name("nbgrader")
    return [str(exe)] if exe.exists() else [sys.executable, "-m", "nbgrader"]


def _normalise(path):
    """Rewrite a notebook without outputs in nbformat's stable JSON (sorted keys, fixed indent)."""
    nb = nbformat.read(path, as_version=4)
    for cell in nb.cells:
        if cell.cell_type == "code":
            cell.outputs = []
            cell.execution_count = None
    nb.metadata.pop("widgets", None)
    return (nbformat.writes(nb) + "\n").encode("utf-8")


def generate_lab(lab, root, db=None):
    """Run ``nbgrader generate_assignment`` for one lab in a scratch course; return its files.

    Parameters
    ----------
    lab : str
        Lab folder name under ``solutions/``.
    root : Path
        Course folder.
    db : Path, optional
        The course gradebook, where nbgrader records the lab (its notebook, grade cells, solution
        cells and checksums) as ``nbgrader autograde`` and formgrader need it; default: none.

    Returns
    -------
    dict
        Relative file name -> bytes of the released lab folder (notebooks normalised).

    Raises
    ------
    ReleaseError
        When nbgrader fails (its log is in the message).
    """
    root = Path(root)
    config_dir = CourseLayout.nbgrader_config_dir()
    with tempfile.TemporaryDirectory(prefix="course-release-") as tmp:
        tmp = Path(tmp)
        shutil.copytree(root / "solutions" / lab, tmp / "solutions" / lab, ignore=_IGNORE)
        db_args = [f"--CourseDirectory.db_url=sqlite:///{Path(db).resolve()}"] if db else ["--no-db"]
        cmd = _nbgrader_command() + ["generate_assignment", lab, f"--CourseDirectory.root={tmp}", *db_args,
                                     "--force", "--log-level=WARN"]
        # nbgrader runs its environment's `alembic` script when it creates a gradebook
        bindir = str(Path(sys.executable).parent)
        env = dict(os.environ, NBGRADER_COURSE_ROOT=str(tmp), PATH=bindir + os.pathsep + os.environ.get("PATH", ""))
        proc = subprocess.run(cmd, cwd=config_dir, env=env, capture_output=True, text=True)
        out_dir = tmp / "labs" / lab
        if proc.returncode != 0 or not out_dir.is_dir():
            raise ReleaseError(f"nbgrader generate_assignment {lab} failed:\n{proc.stdout}\n{proc.stderr}")
        files = {}
        for path in sorted(out_dir.rglob("*")):
            if path.is_dir() or "__pycache__" in path.parts or ".ipynb_checkpoints" in path.parts:
                continue
            rel = path.relative_to(out_dir).as_posix()
            files[rel] = _normalise(path) if path.suffix == ".ipynb" else path.read_bytes()
    return files


def _is_hidden_check(node):
    """True for a function decorated ``@check(..., hidden=True)``; raises if ``hidden`` is not a literal."""
    for dec in getattr(node, "decorator_list", []):
        if not isinstance(dec, ast.Call):
            continue
        name = dec.func.attr if isinstance(dec.func, ast.Attribute) else getattr(dec.func, "id", None)
        if name != "check":
            continue
        for kw in dec.keywords:
            if kw.arg == "hidden":
                if not isinstance(kw.value, ast.Constant):
                    raise ReleaseError(f"line {node.lineno}: hidden= must be the literal True or False")
                return bool(kw.value.value)
            if kw.arg is None:
                raise ReleaseError(f"line {node.lineno}: check(**kwargs) cannot be released safely")
        if len(dec.args) >= 3:
            arg = dec.args[2]
            if not isinstance(arg, ast.Constant):
                raise ReleaseError(f"line {node.lineno}: hidden must be a literal")
            return bool(arg.value)
    return False


def public_checks_source(source, filename="<checks>"):
    """Return a check module's source with every hidden check removed (comments are dropped too).

    Parameters
    ----------
    source : str
        Source of ``autograder/checks/<lab>.py``.
    filename : str, optional
        For error messages.

    Returns
    -------
    str
        Python source of the public module.

    Examples
    --------
    >>> src = '''
    ... from autograder.framework import check
    ... @check("f", points=1)
    ... def test_public(student, rng): pass
    ... @check("f", points=2, hidden=True)
    ... def test_secret(student, rng): pass
    ... '''
    >>> "test_secret" in public_checks_source(src)
    False
    """
    tree = ast.parse(source, filename=filename)
    kept = []
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            if _is_hidden_check(node):
                continue
            if isinstance(node, ast.ClassDef):
                node.body = [n for n in node.body if not _is_hidden_check(n)] or [ast.Pass()]
        kept.append(node)
    note = "Public checks only: the hidden checks were removed when the course was released."
    doc = ast.get_docstring(tree, clean=False)
    if doc is not None:
        kept = kept[1:]
    text = f"{doc.strip()}\n\n{note}" if doc else note
    tree.body = [ast.Expr(ast.Constant(text))] + kept
    return ast.unparse(tree) + "\n"


def build_student_bundle(root, dist, labs_dir=None):
    """Write the student bundle: labs, chapters, course, sim and the public checks.

    Parameters
    ----------
    root : Path
        Course folder.
    dist : Path
        Destination (``dist/student``); replaced.
    labs_dir : Path, optional
        Released labs (default ``root/labs``).

    Returns
    -------
    Path
        ``dist``.
    """
    root, dist = Path(root), Path(dist)
    layout = CourseLayout(root)
    labs_dir = Path(labs_dir) if labs_dir else layout.labs
    if dist.exists():
        shutil.rmtree(dist)
    dist.mkdir(parents=True)
    for name in CourseLayout.BUNDLE_FOLDERS:
        if (root / name).is_dir():
            shutil.copytree(root / name, dist / name, ignore=_IGNORE)
    for instructor_only in INSTRUCTOR_ONLY:  # grading and release tooling stays with the instructor
        target = dist / instructor_only
        if target.is_file():
            target.unlink()
    if labs_dir.is_dir():
        shutil.copytree(labs_dir, dist / "labs", ignore=_IGNORE)
    for name in BUNDLE_TOP_FILES:
        if (root / name).is_file():
            shutil.copy2(root / name, dist / name)
    package = Path(__file__).resolve().parent
    (dist / "autograder" / "checks").mkdir(parents=True)
    for name in STUDENT_AUTOGRADER_FILES:
        shutil.copy2(package / name, dist / "autograder" / name)
    shutil.copy2(package / "checks" / "__init__.py", dist / "autograder" / "checks" / "__init__.py")
    shutil.copy2(package / "checks" / "conftest.py", dist / "autograder" / "checks" / "conftest.py")
    checks = layout.checks
    released = {p.name for p in (labs_dir.iterdir() if labs_dir.is_dir() else []) if p.is_dir()}
    for path in sorted(checks.glob("*.py")) if checks.is_dir() else []:
        if path.stem in released:
            (dist / "autograder" / "checks" / path.name).write_text(
                public_checks_source(path.read_text(), str(path)), encoding="utf-8")
    return dist


def release(root, labs=None, *, labs_dir=None, dist=None, gradebook=None, log=print):
    """Release labs into ``labs/`` and rebuild ``dist/student``.

    Parameters
    ----------
    root : Path
        Course folder.
    labs : list of str, optional
        Labs to release (default: all in ``solutions/``).
    labs_dir : Path, optional
        Where released labs go (default ``root/labs``).
    dist : Path or None, optional
        Student bundle folder (default ``root/dist/student``); ``False`` skips it.
    gradebook : Path or False, optional
        The course gradebook that records every released lab (default ``root/gradebook.db``, the
        one nbgrader's commands use when run from the course root); ``False`` writes none.
    log : callable, optional

    Returns
    -------
    list of Path
        Files written under ``labs_dir``.
    """
    root = Path(root)
    layout = CourseLayout(root)
    labs = list(labs) if labs else layout.lab_names()
    labs_dir = Path(labs_dir) if labs_dir else layout.labs
    written = []
    db = None if gradebook is False else Path(gradebook or root / "gradebook.db")
    for lab in labs:
        if not layout.is_lab(lab):
            raise ReleaseError(f"no instructor notebook for {lab!r} in {layout.solutions}")
        files = generate_lab(lab, root, db)
        target = labs_dir / lab
        if target.exists():
            shutil.rmtree(target)
        for rel, data in files.items():
            path = target / rel
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_bytes(data)
            written.append(path)
        log(f"released {lab}: {', '.join(sorted(files))} -> {target}" + (f" (recorded in {db})" if db else ""))
    if dist is not False:
        bundle = build_student_bundle(root, Path(dist) if dist else layout.dist, labs_dir)
        log(f"student bundle -> {bundle}")
    return written
