"""The student bundle on its own: set up from its README into a fresh venv, every released lab run as a student would.

One fresh venv per test session (``make venv``, the README's set-up command as written, about a minute
with pip's cache warm). Then each released lab, in natural order, runs "Run all" with nbclient in that
venv's kernel: the reference answers filled in, except one function (the first graded one a figure or
table cell uses) that returns a tuple around its answer. "Run all" must reach the end, the ``grade()``
cell under that function must say why it lost points, and ``check()`` must print its table.
"""
from __future__ import annotations

import importlib.metadata
import json
import os
import re
import shlex
import subprocess
import sys
from pathlib import Path

import nbformat

from course import nbcells
import pytest
from packaging.specifiers import SpecifierSet

from autograder import release
from course.layout import CourseLayout

ROOT = Path(__file__).resolve().parents[2]
LAYOUT = CourseLayout(ROOT)
RELEASED = [lab for lab in LAYOUT.lab_names() if LAYOUT.released_notebook(lab).is_file()]
STUDENT_ID = "s1234567"
OLDEST_PYTHON = "3.11.2"  # Debian 12's python3.11, the oldest the course supports

# Runs in the bundle's venv: "Run all" of one notebook; records how far it got.
RUN_ALL = """\
import sys, nbclient, nbformat
nb = nbformat.read(sys.argv[1], as_version=4)
client = nbclient.NotebookClient(nb, timeout=900, kernel_name="python3", resources={"metadata": {"path": sys.argv[3]}})
try:
    client.execute()
    status = "completed"
except nbclient.exceptions.CellExecutionError as exc:
    status = "stopped: " + str(exc)[-3000:]
nbformat.write(nb, sys.argv[2])
print(status)
"""


def test_every_pinned_package_installs_on_the_oldest_supported_python():
    oldest = []
    for line in (ROOT / "requirements.lock").read_text(encoding="utf-8").splitlines():
        name, _, version = line.strip().partition("==")
        if not version or line.startswith("#"):
            continue
        meta = importlib.metadata.metadata(name)
        assert meta["Version"] == version, f"{name}: the venv has {meta['Version']}, the lock pins {version}"
        spec = meta.get("Requires-Python")
        if spec and OLDEST_PYTHON not in SpecifierSet(spec):
            oldest.append(f"{name}=={version} needs Python {spec}")
    assert not oldest, "pinned packages that do not install on Python " + OLDEST_PYTHON + ": " + "; ".join(oldest)
    requires = importlib.metadata.metadata("control-course-kit")["Requires-Python"]
    assert OLDEST_PYTHON in SpecifierSet(requires)


def _clean_env(**extra):
    """The environment of a student's fresh terminal: no venv active, no path into the kit's sources."""
    env = {k: v for k, v in os.environ.items()
           if k not in ("PYTHONPATH", "VIRTUAL_ENV", "COURSE_ROOT", "COURSE_LAB", "COURSE_STUDENT_ID",
                        "JUPYTERHUB_USER", "JUPYTER_PATH", "JUPYTER_DATA_DIR", "PYTEST_CURRENT_TEST")}
    venv_bin = str(Path(sys.executable).parent)
    env["PATH"] = os.pathsep.join(p for p in env.get("PATH", "").split(os.pathsep) if p != venv_bin)
    env["MPLBACKEND"] = "Agg"
    env.update(extra)
    return env


def setup_commands(readme):
    """The commands of the README's first ``bash`` block (its set-up), without comments."""
    block = re.search(r"```bash\n(.*?)```", readme, re.S).group(1)
    return [line.split("#")[0].strip() for line in block.splitlines() if line.split("#")[0].strip()]


@pytest.fixture(scope="module")
def bundle(tmp_path_factory):
    """The bundle built from the committed labs, set up in a fresh venv by its README's own command."""
    dist = release.build_student_bundle(ROOT, tmp_path_factory.mktemp("bundle") / "student")
    commands = setup_commands((dist / "README.md").read_text(encoding="utf-8"))
    assert commands == ["make venv"]
    for command in commands:
        done = subprocess.run(shlex.split(command), cwd=dist, env=_clean_env(), capture_output=True, text=True,
                              timeout=1800)
        assert done.returncode == 0, f"{command!r} failed in the bundle:\n{done.stdout[-3000:]}\n{done.stderr[-3000:]}"
    return dist


def test_readme_is_written_for_students(tmp_path):
    dist = release.build_student_bundle(ROOT, tmp_path / "student")
    text = (dist / "README.md").read_text(encoding="utf-8")
    for lab in RELEASED:
        assert f"`labs/{lab}/{LAYOUT.released_notebook(lab).name}`" in text
    for needle in ("make venv", "export COURSE_STUDENT_ID=", "JUPYTERHUB_USER", "anonymous", "check()",
                   'check("', "## Submitting", "nbgrader submit"):
        assert needle in text, needle
    # nothing of the maintainers' repository, which the bundle does not hold
    for absent in ("solutions/", "make demo", "make test", "docs/"):
        assert absent not in text, absent
    assert "venv:" in (dist / "Makefile").read_text(encoding="utf-8")


def _graded_functions(nb):
    return [m for c in nb.cells if c.cell_type == "code" and nbcells.is_grade(c)
            for m in re.findall(r'grade\("(\w+)"', c.source)]


def student_notebook(lab, wrong):
    """The released notebook with the reference answers filled in and ``wrong`` returning a tuple.

    ``wrong=None`` picks the first graded function that a figure or table cell (``pending``) uses.
    Returns ``(notebook, wrong)``.
    """
    released = nbformat.read(LAYOUT.released_notebook(lab), as_version=4)
    solution = nbformat.read(LAYOUT.solution_notebook(lab), as_version=4)
    answers = {nbcells.grade_id(c): c.source for c in solution.cells
               if c.cell_type == "code" and nbcells.is_solution(c)}
    graded = _graded_functions(released)
    figure_text = "\n".join(c.source for c in released.cells if c.cell_type == "code" and "pending(" in c.source)
    if wrong is None:
        wrong = next((f for f in graded if re.search(rf"\b{f}\(", figure_text)), graded[0])
    for cell in released.cells:
        if cell.cell_type == "code" and nbcells.is_solution(cell):
            source = "\n".join(line for line in answers[nbcells.grade_id(cell)].splitlines()
                               if line.strip() not in ("### BEGIN SOLUTION", "### END SOLUTION"))
            if re.search(rf"^def {wrong}\(", source, re.M):
                source += (f"\n\n\n_answer_{wrong} = {wrong}\n\n\ndef {wrong}(*args, **kwargs):\n"
                           f"    return (_answer_{wrong}(*args, **kwargs), None)   # the student's mistake\n")
            cell.source = source
    probe = nbformat.v4.new_code_cell("import sys, autograder\nprint('KIT', autograder.__file__, sys.prefix)")
    released.cells.insert(0, probe)
    return released, wrong


def _text(cell):
    parts = []
    for out in cell.get("outputs", []):
        if out.get("output_type") == "stream":
            parts.append(out.get("text", ""))
        elif "data" in out:
            parts.append(out["data"].get("text/plain", ""))
        elif out.get("output_type") == "error":
            parts.append("\n".join(out.get("traceback", [])))
    return "".join(parts)


@pytest.mark.slow
@pytest.mark.parametrize("lab", RELEASED)
def test_run_all_with_a_wrong_return_type_reaches_check(bundle, lab, tmp_path):
    nb, wrong = student_notebook(lab, None)
    folder = bundle / "labs" / lab
    source, executed = tmp_path / "student.ipynb", tmp_path / "executed.ipynb"
    nbformat.write(nb, source)
    (tmp_path / "run_all.py").write_text(RUN_ALL, encoding="utf-8")
    done = subprocess.run([str(bundle / ".venv" / "bin" / "python"), str(tmp_path / "run_all.py"), str(source),
                           str(executed), str(folder)], cwd=folder, capture_output=True, text=True, timeout=1800,
                          env=_clean_env(COURSE_STUDENT_ID=STUDENT_ID))
    assert done.returncode == 0, done.stderr[-3000:]
    status = done.stdout.strip().splitlines()[-1] if done.stdout.strip() else done.stderr[-3000:]
    assert status == "completed", f"{lab}: 'Run all' stopped ({wrong} returns a tuple):\n{done.stdout[-3000:]}"
    cells = nbformat.read(executed, as_version=4).cells
    kit = _text(cells[0])
    assert str(bundle) in kit and str(bundle / ".venv") in kit, f"not the bundle's own kit and venv: {kit}"
    grade_cells = [c for c in cells if c.cell_type == "code" and nbcells.is_grade(c)
                   and f'grade("{wrong}"' in c.source]
    assert grade_cells, f"{lab}: no grade cell for {wrong}"
    said = _text(grade_cells[0])
    assert "tuple" in said and wrong in said, f"{lab}: the grade cell under {wrong} does not say why:\n{said}"
    table = _text([c for c in cells if c.cell_type == "code" and c.source.strip() == "check()"][-1])
    assert "public checks:" in table, f"{lab}: check() printed no table:\n{table}"
    row = [line for line in table.splitlines() if f" {wrong} " in f" {line} " and "/" in line]
    assert row and all("passed" not in line for line in row), f"{lab}: {wrong}'s rows in the table:\n{table}"
    assert "anonymous" not in table and "COURSE_STUDENT_ID" not in table  # the id was set: no warning
