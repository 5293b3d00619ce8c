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
import contextlib
import json
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import nbformat

from course.layout import KIT_ROOT, CourseLayout, natural_key

__all__ = ["lab_names", "generate_lab", "generate_labs", "public_checks_source", "release", "build_student_bundle",
           "student_readme", "STUDENT_MAKEFILE", "ReleaseError"]

# kept importable under their old names; the one definition is course.layout.CourseLayout
STUDENT_AUTOGRADER_FILES = CourseLayout.STUDENT_AUTOGRADER_FILES
BUNDLE_TOP_FILES = CourseLayout.BUNDLE_TOP_FILES
INSTRUCTOR_ONLY = CourseLayout.INSTRUCTOR_ONLY_FILES
_IGNORE = shutil.ignore_patterns("__pycache__", "*.pyc", ".ipynb_checkpoints")

#: The student bundle's Makefile: ``make venv`` creates ``.venv`` from the lock and installs the kit
#: itself (without it a lab fails with ``ModuleNotFoundError: autograder``); ``make lab`` opens JupyterLab.
STUDENT_MAKEFILE = """\
# `make venv` once: .venv with every package pinned in requirements.lock, and this kit itself.
# `make lab` then opens JupyterLab. Needs Python 3.11 (3.11.2 or newer).
PYTHON ?= $(shell command -v python3.11 || command -v python3)
VENV   := .venv
STAMP  := $(VENV)/.installed

.PHONY: venv lab

$(STAMP): requirements.lock pyproject.toml
\t@test -x $(VENV)/bin/python || $(PYTHON) -m venv $(VENV)
\t$(VENV)/bin/python -m pip install --quiet --disable-pip-version-check -r requirements.lock
\t$(VENV)/bin/python -m pip install --quiet --disable-pip-version-check --no-deps --no-build-isolation -e .
\t@touch $(STAMP)

venv: $(STAMP)

lab: $(STAMP)
\t$(VENV)/bin/jupyter lab
"""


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
    return generate_labs([lab], root, db)[lab]


#: Run in one child process for all the labs of a release: nbgrader's start-up (about 3 s of imports)
#: is paid once, not once per lab. Each lab gets its own scratch course and configuration.
_WORKER = """
import json, logging, os, sys
sys.path.append(sys.argv[1])  # the kit, for its start-up helper only (nbgrader's own modules come first)
from course.startup import skip_slow_imports
skip_slow_imports()
logging.basicConfig(level=logging.WARNING, stream=sys.stderr, format="[%(name)s] %(levelname)s | %(message)s")
from traitlets.config.loader import PyFileConfigLoader
from nbgrader.coursedir import CourseDirectory
from nbgrader.converters import GenerateAssignment
for job in json.loads(sys.stdin.read()):
    os.environ["NBGRADER_COURSE_ROOT"] = job["root"]  # read by the course's nbgrader_config.py
    cfg = PyFileConfigLoader("nbgrader_config.py", path=os.getcwd()).load_config()
    cfg.CourseDirectory.root = job["root"]
    if job["db"]:
        cfg.CourseDirectory.db_url = job["db"]
    else:  # what nbgrader's --no-db flag sets
        cfg.SaveCells.enabled = False
        cfg.GenerateAssignment.no_database = True
    cfg.BaseConverter.force = True
    cfg.GenerateAssignment.create_assignment = True
    coursedir = CourseDirectory(config=cfg)
    coursedir.assignment_id = job["lab"]
    app = GenerateAssignment(coursedir=coursedir, config=cfg, log=logging.getLogger("nbgrader"))
    try:
        app.start()
    except BaseException as exc:
        print(json.dumps({"lab": job["lab"], "error": f"{type(exc).__name__}: {exc}"}), flush=True)
        sys.exit(1)
    print(json.dumps({"lab": job["lab"], "error": None}), flush=True)
"""


def generate_labs(labs, root, db=None):
    """Run nbgrader's ``generate_assignment`` for several labs in one child process; return their files.

    Parameters
    ----------
    labs : list of str
        Lab folder names under ``solutions/``.
    root : Path
        Course folder.
    db : Path, optional
        The course gradebook that records each lab (see :func:`generate_lab`); default: none.

    Returns
    -------
    dict
        ``{lab: {relative file name: bytes}}`` of each released lab folder (notebooks normalised).

    Raises
    ------
    ReleaseError
        When nbgrader fails on a lab (its log is in the message); no lab's files are returned then.
    """
    root = Path(root)
    config_dir = CourseLayout.nbgrader_config_dir()
    db_url = f"sqlite:///{Path(db).resolve()}" if db else None
    with tempfile.TemporaryDirectory(prefix="course-release-") as tmp:
        tmp = Path(tmp)
        jobs = []
        for lab in labs:
            scratch = tmp / lab  # one scratch course per lab, as nbgrader would have for each command
            shutil.copytree(root / "solutions" / lab, scratch / "solutions" / lab, ignore=_IGNORE)
            jobs.append({"lab": lab, "root": str(scratch), "db": db_url})
        # nbgrader runs its environment's `alembic` script when it creates a gradebook
        bindir = str(Path(sys.executable).parent)
        env = dict(os.environ, PATH=bindir + os.pathsep + os.environ.get("PATH", ""))
        proc = subprocess.run([sys.executable, "-c", _WORKER, str(KIT_ROOT)], cwd=config_dir, env=env, input=json.dumps(jobs),
                              capture_output=True, text=True)
        done = {}
        for line in proc.stdout.splitlines():
            with contextlib.suppress(ValueError):
                row = json.loads(line)
                if isinstance(row, dict) and "lab" in row:
                    done[row["lab"]] = row["error"]
        out = {}
        for lab in labs:
            out_dir = tmp / lab / "labs" / lab
            if proc.returncode != 0 or done.get(lab, "not run") is not None or not out_dir.is_dir():
                why = done.get(lab) or "nbgrader did not finish it"
                raise ReleaseError(f"nbgrader generate_assignment {lab} failed ({why}):\n{proc.stdout}\n{proc.stderr}")
            files = {}
            for path in sorted(out_dir.rglob("*")):
                if path.is_dir() or "__pycache__" in path.parts or ".ipynb_checkpoints" in path.parts:
                    continue
                rel = path.relative_to(out_dir).as_posix()
                files[rel] = _normalise(path) if path.suffix == ".ipynb" else path.read_bytes()
            out[lab] = files
    return out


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


def _notebook_title(path):
    """The first line of a notebook's first markdown cell, without the leading ``#``."""
    try:
        nb = nbformat.read(path, as_version=4)
    except Exception:
        return path.stem
    for cell in nb.cells:
        if cell.cell_type == "markdown" and cell.source.strip():
            return cell.source.strip().splitlines()[0].lstrip("#").strip()
    return path.stem


def student_readme(labs, chapters):
    """Return the README of the student bundle: what it holds, set-up, the student id, ``check()``, submitting.

    Parameters
    ----------
    labs : list of (str, str)
        ``(relative notebook path, title)`` of every released lab, in natural order.
    chapters : list of (str, str)
        ``(relative notebook path, title)`` of every chapter.

    Returns
    -------
    str
        Markdown; its first ``bash`` block is the set-up command (``tests/autograder/test_student_bundle.py``
        runs it as written).

    Examples
    --------
    >>> text = student_readme([("labs/lab1/lab1.ipynb", "Lab 1")], [])
    >>> "make venv" in text and "COURSE_STUDENT_ID" in text
    True
    """
    lab_rows = "\n".join(f"| `{path}` | {title} |" for path, title in labs) or "| (none yet) | |"
    chapter_rows = "\n".join(f"| `{path}` | {title} |" for path, title in chapters) or "| (none) | |"
    return f"""\
# Feedback control and robotics: the student bundle

Everything you need to do the labs on your own computer: the lab notebooks to fill in, the chapters that
explain the theory, and the self-checks that tell you what is still wrong.

## What is in it

| path | what |
| --- | --- |
| `labs/` | the lab notebooks you fill in and submit |
| `chapters/` | the theory, one notebook per topic (run them, change them) |
| `course/`, `sim/`, `autograder/`, `coursekit/` | the course's code: models, the simulator, the self-checks, the `course` command |
| `Makefile`, `pyproject.toml`, `requirements.lock` | the set-up: every package pinned to a tested version |

Labs:

| notebook | topic |
| --- | --- |
{lab_rows}

Chapters:

| notebook | topic |
| --- | --- |
{chapter_rows}

## Set up (once)

You need Python 3.11 (3.11.2 or newer) and `make`. In this folder run:

```bash
make venv
```

It creates `.venv/` with every package at the version in `requirements.lock`, and installs this kit into it
(the notebooks import `autograder`, `course` and `sim` from it). It takes a few minutes the first time.
Without `make` (for example on Windows), the same three steps by hand:

```
python3.11 -m venv .venv
.venv/bin/python -m pip install -r requirements.lock
.venv/bin/python -m pip install --no-deps --no-build-isolation -e .
```

(on Windows the programs are in `.venv\\Scripts\\` instead of `.venv/bin/`).

## Your student id: set it before you start

Every lab draws **your own** numbers (your arm's inertia, your motor, your delay) from your student id, and the
grader uses the same id to check your answers. Set it in the terminal that starts JupyterLab:

```bash
export COURSE_STUDENT_ID=your-id    # the id your course gave you (Windows: set COURSE_STUDENT_ID=your-id)
.venv/bin/jupyter lab               # then open labs/lab1/lab1.ipynb
```

On the course's JupyterHub the id is your hub user name (`JUPYTERHUB_USER`), so there is nothing to set.
With neither variable set, the labs use the id `anonymous` and `check()` prints a warning at the top of its
table: those are not your numbers, and what you compute with them will not match your grade.

## Working on a lab

Write each function where it says `raise NotImplementedError`. Under each function a `grade("name")` cell
shows the points it earns on the public checks and, for each failing check, one line saying why. At the end of
the notebook:

```python
check()                     # every public check of this lab, as a table with the reason of each failure
check("closed_loop_poles")  # the checks of one function
```

A failing check says what it called, with which inputs, what kind of answer it expected and what came back.
The figure and table cells use your functions; while one is unwritten or returns something unexpected they
print a short note naming it instead of stopping, so "Run all" always reaches `check()`. The same checks, and
some hidden ones with other inputs, grade your submission: passing every public check is necessary, not
sufficient.

## Submitting

Save the notebook (with your answers to the written questions) and hand in the `.ipynb` file, keeping its name
(`labs/lab1/lab1.ipynb` is handed in as `lab1.ipynb`). On the course's JupyterHub use the Assignments tab, or
`nbgrader submit lab1 --course=<course id>` in a terminal; otherwise upload the file where your course asks.
You may submit again; the newest submission counts. Do not rename the functions or delete the `grade(...)`
cells: the grader looks for them.
"""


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
    labs = [(p.relative_to(dist).as_posix(), _notebook_title(p))
            for lab in sorted((d.name for d in (dist / "labs").iterdir() if d.is_dir()) if (dist / "labs").is_dir()
                              else [], key=natural_key)
            for p in sorted((dist / "labs" / lab).glob("*.ipynb"))]
    chapters = [(p.relative_to(dist).as_posix(), _notebook_title(p)) for p in sorted((dist / "chapters").glob("*.ipynb"))]
    (dist / "README.md").write_text(student_readme(labs, chapters), encoding="utf-8")
    (dist / "Makefile").write_text(STUDENT_MAKEFILE, encoding="utf-8")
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
    generated = generate_labs(labs, root, db)  # every lab generated before any is written
    for lab in labs:
        files = generated[lab]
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
