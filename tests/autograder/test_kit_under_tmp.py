"""Grading works when the kit (and its environment) live under /tmp, which the sandbox replaces.

A CI job or an instructor may clone the kit into /tmp; the sandbox mounts a private /tmp for each
submission, and must keep the kit's own folders visible (read-only) underneath it.
"""
import csv
import os
import shutil
import subprocess
import sys
from pathlib import Path

from course.layout import KIT_ROOT as ROOT


def test_grading_a_kit_cloned_under_tmp(tmp_path):
    assert str(tmp_path).startswith("/tmp/"), "this test needs pytest's tmp_path under /tmp"
    kit = tmp_path / "kit"
    files = subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True, check=True).stdout.split()
    for name in files:
        if name.startswith(("solutions/lab4", "labs/lab4", "autograder/", "course/", "sim/", "coursekit/")):
            (kit / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(ROOT / name, kit / name)
    (kit / ".venv").symlink_to(ROOT / ".venv")
    sys.path.insert(0, str(kit))
    try:
        from autograder.synth import sample_class
    finally:
        sys.path.pop(0)
    wanted = {"ada_full", "dmitri_untouched", "o'brien_empty"}
    for sid, (_, data) in sample_class("lab4", root=ROOT).items():
        if sid in wanted:
            (kit / "submitted" / sid / "lab4").mkdir(parents=True)
            (kit / "submitted" / sid / "lab4" / "lab4.ipynb").write_bytes(data)
    env = dict(os.environ, PYTHONPATH=str(kit), MPLBACKEND="Agg")
    done = subprocess.run([str(kit / ".venv" / "bin" / "python"), "-m", "coursekit", "grade", "lab4", "submitted",
                           "--out", "out", "--jobs", "2", "--quiet"], cwd=kit, env=env, capture_output=True,
                          text=True, timeout=600)
    assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-2000:]
    rows = {r["student_id"]: r for r in csv.DictReader(open(kit / "out" / "grades.csv", encoding="utf-8"))}
    assert float(rows["ada_full"]["score"]) == float(rows["ada_full"]["max_score"]) > 0
    assert float(rows["dmitri_untouched"]["score"]) == 0.0
    assert rows["o'brien_empty"]["status"] == "invalid"
    if shutil.which("bwrap"):
        assert rows["ada_full"]["sandbox"] == "bwrap"
