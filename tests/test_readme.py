"""Every command in the README works as written.

Commands are read from the README's ``bash`` blocks. Most are run here, in order, in a scratch copy of
the kit that shares its environment. The few that this test cannot run (the test suite itself, a
server, the long main job) are listed in ``RUN_ELSEWHERE`` with the test that runs them, and that
test must exist and name the command.
"""
from __future__ import annotations

import csv
import os
import re
import shlex
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"

#: command -> (test file that runs it, text that test must contain)
RUN_ELSEWHERE = {
    "make test": (".ci/run", "make test"),
    ".venv/bin/jupyter lab": ("tests/browser/test_jupyterlab.py", "jupyter"),
    ".venv/bin/course check": ("tests/test_course_check.py", "check_lab"),
    ".venv/bin/course sim roger": ("tests/test_readme.py", "test_simulator_window_starts"),
}


def readme_commands():
    """Return the commands of the README's bash blocks, in order, without comments."""
    blocks = re.findall(r"```bash\n(.*?)```", README.read_text(encoding="utf-8"), re.S)
    commands = []
    for block in blocks:
        for line in block.splitlines():
            line = line.split("  #")[0].strip()
            if line and not line.startswith("#"):
                commands.append(line)
    return commands


def test_commands_run_elsewhere_are_really_run_there():
    commands = readme_commands()
    for command, (where, needle) in RUN_ELSEWHERE.items():
        assert command in commands, f"RUN_ELSEWHERE names {command!r}, which the README no longer shows"
        text = (ROOT / where).read_text(encoding="utf-8")
        assert needle in text, f"{where} is said to run {command!r} but does not mention {needle!r}"


@pytest.fixture(scope="module")
def scratch_kit(tmp_path_factory):
    """A copy of the kit's sources (not its environment or build output) to run commands in."""
    dest = tmp_path_factory.mktemp("kit") / "kit"
    ignore = shutil.ignore_patterns(".venv", "build", "dist", ".git", "__pycache__", "*.egg-info", ".pytest_cache")
    shutil.copytree(ROOT, dest, ignore=ignore)
    (dest / ".venv").symlink_to(ROOT / ".venv")
    # The fingerprint cache of executed chapters is shared with the kit (same sources, COURSE_FAST=1):
    # what tests/test_chapters.py has executed is reused by the demo's site build, and the other way round.
    (ROOT / "build" / "executed").mkdir(parents=True, exist_ok=True)
    (dest / "build").mkdir()
    (dest / "build" / "executed").symlink_to(ROOT / "build" / "executed")
    return dest


def _run(command, cwd, timeout=600, env_extra=None):
    env = dict(os.environ, MPLBACKEND="Agg", SDL_VIDEODRIVER="dummy", SDL_AUDIODRIVER="dummy", COURSE_FAST="1",
               **(env_extra or {}))
    # The scratch copy imports its own sources: point Python at them before the editable install.
    env["PYTHONPATH"] = str(cwd)
    return subprocess.run(shlex.split(command), cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout)


def test_readme_commands_work_as_written(scratch_kit):
    from autograder.synth import write_sample_class

    ran, demo_stdout = [], []
    for command in readme_commands():
        if command in RUN_ELSEWHERE:
            continue
        if " grade " in command:
            # The instructor section grades `submitted/`: give it a class to grade.
            write_sample_class("lab1" if "lab1" in command else command.split()[2], scratch_kit / "submitted",
                               root=scratch_kit, size=8)
        if command.startswith("make "):
            # The copy shares the kit's environment: a make target that would reinstall it from the copy
            # would re-point the kit's editable install at a temporary folder. Refuse instead.
            fresh = _run("make -q venv", scratch_kit)
            assert fresh.returncode == 0, f"{command!r} would rebuild the shared environment; run it in the kit first"
        done = _run(command, scratch_kit, timeout=1800)
        if command == "make demo":
            demo_stdout.append(done.stdout)
        assert done.returncode == 0, f"README command failed: {command}\n{done.stdout[-2000:]}\n{done.stderr[-2000:]}"
        ran.append(command)
    assert any("course release" in c for c in ran) and any("course grade" in c for c in ran)
    assert "make demo" in ran
    grades = scratch_kit / "build" / "grades" / "lab1" / "grades.csv"
    assert grades.exists() and grades.read_text(encoding="utf-8").count("\n") >= 9
    assert (scratch_kit / "build" / "grades" / "lab1" / "export.csv").exists()
    check_demo_outputs(scratch_kit, demo_stdout[0])


def check_demo_outputs(kit, text, class_size=12):
    """What `make demo` must leave behind and say: site, bundle, and per lab a sheet and feedback pages."""
    out = kit / "build" / "demo"
    labs = sorted(p.name for p in (kit / "solutions").glob("lab*"))
    assert "Worked examples of the source documents" in text and "Gradebook summary" in text
    site = kit / "build" / "site" / "index.html"
    assert site.exists() and f"chapter site     : {site}" in text
    assert (kit / "dist" / "student" / "labs").is_dir()
    for lab in labs:
        sheet = out / "grades" / lab / "grades.csv"
        assert f"{lab} grade sheet : {sheet}" in text
        rows = {r["student_id"]: r for r in csv.DictReader(open(sheet, encoding="utf-8"))}
        assert len(rows) == class_size, f"{lab}: {len(rows)} rows"
        full = rows["ada_full"]
        assert float(full["score"]) == float(full["max_score"]) > 0, f"{lab}: the reference answers lost points"
        assert float(rows["dmitri_untouched"]["score"]) == 0.0
        assert rows["o'brien_empty"]["status"] != "graded" and float(rows["o'brien_empty"]["score"]) == 0.0
        mistakes = [r for sid, r in rows.items() if sid.startswith("student_")]
        assert mistakes and all(float(r["score"]) < float(r["max_score"]) for r in mistakes), f"{lab}: a mistake scored full"
        assert len(list((out / "grades" / lab / "feedback").glob("*.html"))) == class_size


def test_simulator_window_starts(scratch_kit):
    """`course sim roger` opens its window (a dummy video driver here) and runs until stopped."""
    env = dict(os.environ, SDL_VIDEODRIVER="dummy", SDL_AUDIODRIVER="dummy", PYTHONPATH=str(scratch_kit))
    proc = subprocess.Popen([sys.executable, "-m", "coursekit", "sim", "roger"], cwd=scratch_kit, env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        out, err = proc.communicate(timeout=8)
        pytest.fail(f"the viewer exited by itself (status {proc.returncode}):\n{out[-1000:]}\n{err[-1000:]}")
    except subprocess.TimeoutExpired:
        pass  # still running its event loop: it started
    finally:
        proc.kill()
        proc.wait()
