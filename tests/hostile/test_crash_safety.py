"""Kill ``course grade`` with SIGKILL at random points, restart it, and check that every submission ends up
graded exactly once (a result file, once written, never changes), that grades.csv and the gradebook agree,
and that no sandbox process survives its grader."""
import csv
import os
import random
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from autograder import synth
from autograder.sandbox import UID_BASE, bwrap_path

import corpus  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent.parent


UIDS = range(UID_BASE + 700, UID_BASE + 720)  # slot uids of this test only (AUTOGRADER_UID_BASE below)


def _leftovers(graders=()):
    """Sandbox processes (this test's slot uids) and zygotes of the given grader pids still alive."""
    tags = [f"grader={pid}".encode() for pid in graders]
    found = []
    for pid in filter(str.isdigit, os.listdir("/proc")):
        try:
            status = Path(f"/proc/{pid}/status").read_text()
            cmd = Path(f"/proc/{pid}/cmdline").read_bytes()
        except OSError:
            continue
        uid = int(next(ln for ln in status.splitlines() if ln.startswith("Uid:")).split()[1])
        if "State:\tZ" in status:
            continue
        if uid in UIDS or (b"zygote_main" in cmd and any(t in cmd for t in tags)) or b"crash-safety-out" in cmd:
            found.append(pid)
    return found


def _snapshot(out):
    folder = out / "results"
    return {p.name: p.read_bytes() for p in folder.glob("*.json")} if folder.is_dir() else {}


def _wait_gone(graders, deadline=10.0):
    end = time.monotonic() + deadline
    while _leftovers(graders) and time.monotonic() < end:
        time.sleep(0.2)
    return _leftovers(graders)


@pytest.mark.skipif(not bwrap_path(), reason="needs bubblewrap: tools/system-deps.sh test installs it")
def test_sigkill_at_random_points_then_resume(tmp_path):
    rng = random.Random(20261212)
    subs = tmp_path / "submitted"
    ids = []
    for i in range(10):
        sid = f"student {i:02d} ü"
        body = synth.append(corpus.FULL, "import time\ntime.sleep(0.8)") if i % 2 else corpus.FULL
        (subs / sid / corpus.LAB).mkdir(parents=True)
        (subs / sid / corpus.LAB / f"{corpus.LAB}.ipynb").write_bytes(synth.to_bytes(body))
        ids.append(sid)
    out = tmp_path / "crash-safety-out"
    cmd = [sys.executable, "-m", "coursekit", "grade", corpus.LAB, str(subs), "--out", str(out), "--root", str(corpus.TOY),
           "--jobs", "2", "--quiet", "--cell-timeout", "2", "--call-timeout", "2"]
    env = dict(os.environ, MPLBACKEND="Agg", AUTOGRADER_UID_BASE=str(UIDS.start))
    seen = {}
    kills = 0
    # run 1: killed soon after the first result lands; run 2: killed at a random moment (maybe still starting);
    # run 3: allowed to finish
    for attempt in range(3):
        proc = subprocess.Popen(cmd, cwd=ROOT, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        if attempt == 0:
            end = time.monotonic() + 120
            while not _snapshot(out) and proc.poll() is None and time.monotonic() < end:
                time.sleep(0.05)
            time.sleep(rng.uniform(0.0, 0.6))
        elif attempt == 1:
            time.sleep(rng.uniform(0.5, 6.0))
        if attempt < 2 and proc.poll() is None:
            proc.send_signal(signal.SIGKILL)
            kills += 1
        assert proc.wait(timeout=300) in (0, -signal.SIGKILL)
        assert _wait_gone([proc.pid]) == [], "a sandbox process outlived its grader"
        now = _snapshot(out)
        for name, data in seen.items():
            assert now.get(name) == data, f"{name} was graded twice"
        seen = now
        leftovers = list((out / "results").glob(".~tmp-*")) if (out / "results").is_dir() else []
        if attempt < 2:
            assert len(leftovers) <= 2  # at most the files being written when the kill hit
    assert kills >= 1
    assert len(seen) == len(ids)
    rows = {r["student_id"]: float(r["score"]) for r in csv.DictReader(open(out / "grades.csv", encoding="utf-8"))}
    assert set(rows) == set(ids) and all(v == corpus.ALL for v in rows.values())
    from nbgrader.api import Gradebook

    with Gradebook(f"sqlite:///{out / 'gradebook.db'}") as gb:
        book = {s.student.id: s.score for s in gb.assignment_submissions(corpus.LAB)}
    assert book == rows
