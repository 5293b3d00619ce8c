"""Every command in the README works as written.

Commands are read from the README's ``bash`` blocks. Most are run here, in order, in a scratch copy of
the kit that shares its environment. The few that this test cannot run (the test suite itself, a
server, the long main job) are listed in ``RUN_ELSEWHERE`` with the test that runs them, and that
test must exist and name the command.
"""
from __future__ import annotations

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
    "make demo": ("tests/test_demo.py", "course demo"),
    ".venv/bin/jupyter lab": ("tests/browser/test_jupyterlab.py", "jupyter"),
    ".venv/bin/course check": ("tests/test_course_check.py", "check_lab"),
    ".venv/bin/course build": ("tests/test_demo.py", "course demo"),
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
    return dest


def _run(command, cwd, timeout=600, env_extra=None):
    env = dict(os.environ, MPLBACKEND="Agg", SDL_VIDEODRIVER="dummy", SDL_AUDIODRIVER="dummy",
               **(env_extra or {}))
    # The scratch copy imports its own sources: point Python at them before the editable install.
    env["PYTHONPATH"] = str(cwd)
    return subprocess.run(shlex.split(command), cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout)


def test_readme_commands_work_as_written(scratch_kit):
    from course.sample_class import write_sample_class

    ran = []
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
            fresh = _run(command.replace("make ", "make -q ", 1), scratch_kit)
            assert fresh.returncode == 0, f"{command!r} would rebuild the shared environment; run it in the kit first"
        done = _run(command, scratch_kit)
        assert done.returncode == 0, f"README command failed: {command}\n{done.stdout[-2000:]}\n{done.stderr[-2000:]}"
        ran.append(command)
    assert any("course release" in c for c in ran) and any("course grade" in c for c in ran)
    grades = scratch_kit / "build" / "grades" / "lab1" / "grades.csv"
    assert grades.exists() and grades.read_text(encoding="utf-8").count("\n") >= 9


def test_simulator_window_starts(scratch_kit):
    """`course sim roger` opens its window (a dummy video driver here) and runs until stopped."""
    env = dict(os.environ, SDL_VIDEODRIVER="dummy", SDL_AUDIODRIVER="dummy", PYTHONPATH=str(scratch_kit))
    proc = subprocess.Popen([sys.executable, "-m", "course", "sim", "roger"], cwd=scratch_kit, env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        out, err = proc.communicate(timeout=8)
        pytest.fail(f"the viewer exited by itself (status {proc.returncode}):\n{out[-1000:]}\n{err[-1000:]}")
    except subprocess.TimeoutExpired:
        pass  # still running its event loop: it started
    finally:
        proc.kill()
        proc.wait()
