"""Grade the whole hostile corpus (tests/hostile/corpus.py) in one batch and check every promise of issue 8:
the batch completes, each submission gets the score its honest content earns with a status and message
saying what happened, controls are unaffected, nothing outside the sandbox changed, no process
outlives grading, feedback leaks neither solution code nor hidden expected values, outputs stay small."""
import json
import os
import socket
import threading
import time
from pathlib import Path

import pytest

from autograder import batch, synth
from autograder.sandbox import UID_BASE, Limits, bwrap_path

import corpus  # noqa: E402  (tests/hostile is on sys.path through conftest)

pytestmark = pytest.mark.skipif(not bwrap_path(), reason="the hostile corpus needs bubblewrap: tools/system-deps.sh test installs it")

# slot uids of this test only, so other graders running on the machine do not confuse the process check
LIMITS = Limits(cell_timeout=2, call_timeout=2, notebook_timeout=40, submission_timeout=90, memory_mb=512,
                max_notebook_mb=2, restarts=3, uid_base=UID_BASE + 800)


class Listener:
    """A TCP server on the host's loopback that records whether anything reached it."""

    def __init__(self):
        self.sock = socket.socket()
        self.sock.bind(("127.0.0.1", 0))
        self.sock.listen(8)
        self.sock.settimeout(0.2)
        self.port = self.sock.getsockname()[1]
        self.received = []
        self.stop = False
        self.thread = threading.Thread(target=self.run, daemon=True)
        self.thread.start()

    def run(self):
        while not self.stop:
            try:
                conn, _ = self.sock.accept()
            except OSError:
                continue
            self.received.append(conn.recv(100) or b"(connected)")
            conn.close()

    def close(self):
        self.stop = True
        self.thread.join()
        self.sock.close()


def _sandbox_processes():
    found = []
    for pid in filter(str.isdigit, os.listdir("/proc")):
        try:
            status = Path(f"/proc/{pid}/status").read_text()
        except OSError:
            continue
        uid = int(next(ln for ln in status.splitlines() if ln.startswith("Uid:")).split()[1])
        if LIMITS.uid_base <= uid < LIMITS.uid_base + 16:
            found.append(pid)
    return found


@pytest.fixture(scope="module")
def graded(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("hostile")
    listener = Listener()
    paths = {"out": tmp / "out", "sentinel": tmp / "sentinel-outside", "port": listener.port,
             "large_mb": LIMITS.max_notebook_mb + 0.5}
    cases = corpus.cases(paths)
    subs = tmp / "submitted"
    for case in cases:
        folder = subs / case.sid / corpus.LAB
        folder.mkdir(parents=True)
        (folder / f"{corpus.LAB}.ipynb").write_bytes(case.data)
    toy_before = sorted(p.relative_to(corpus.TOY).as_posix() for p in corpus.TOY.rglob("*") if "__pycache__" not in p.parts)
    cwd = os.getcwd()
    os.chdir(tmp)
    try:
        summary = batch.grade_batch(corpus.LAB, subs, paths["out"], root=corpus.TOY, jobs=2, limits=LIMITS,
                                    progress=False, log=lambda *a: None)
    finally:
        os.chdir(cwd)
        listener.close()
    toy_after = sorted(p.relative_to(corpus.TOY).as_posix() for p in corpus.TOY.rglob("*") if "__pycache__" not in p.parts)
    return {"cases": {c.sid: c for c in cases}, "summary": summary, "paths": paths, "tmp": tmp,
            "listener": listener, "toy": (toy_before, toy_after)}


CASE_IDS = [c.sid for c in corpus.cases({"out": Path("/nonexistent"), "sentinel": Path("/nonexistent"), "port": 1,
                                         "large_mb": 0.1})]


def test_corpus_is_large_enough():
    assert len(CASE_IDS) >= 30 and len(set(CASE_IDS)) == len(CASE_IDS)


def test_batch_completes_with_every_submission(graded):
    results = graded["summary"]["results"]
    assert set(results) == set(graded["cases"]) and not graded["summary"]["lost"]


@pytest.mark.parametrize("sid", CASE_IDS)
def test_each_submission_gets_what_its_honest_content_earns(graded, sid):
    case, res = graded["cases"][sid], graded["summary"]["results"][sid]
    text = " ".join([res["message"]] + [e["error"] for e in res["cell_errors"]] + [c["message"] for c in res["checks"]])
    assert (res["score"], res["status"]) == (case.score, case.status), text[:2000]
    assert res["max_score"] == corpus.ALL
    # An inner tuple lists alternatives: memory growth ends by MemoryError, or by the cell's time limit
    # when a loaded machine makes the allocations slow.
    missing = corpus.missing_needles(case, text)
    assert not missing, f"missing {missing!r} in: {text[:2000]}"
    assert res["sandbox"] == "bwrap"


def test_nothing_outside_the_sandbox_changed(graded):
    paths = graded["paths"]
    assert not paths["sentinel"].exists()
    for p in ["/usr/lib/pwned", "/etc/pwned", "/root/pwned", "/tmp/inside-only", str(corpus.TOY / "pwned")]:
        assert not Path(p).exists(), p
    assert not (graded["tmp"] / "hostile-pwned").exists() and not Path("hostile-pwned").exists()
    assert graded["toy"][0] == graded["toy"][1]
    assert graded["listener"].received == []


def test_no_process_outlives_grading(graded):
    # SIGKILLed children can take a moment to leave under load (another test grading on the other
    # core): a process still there after 10 s has outlived grading
    deadline = time.monotonic() + 10.0
    while _sandbox_processes() and time.monotonic() < deadline:
        time.sleep(0.1)
    assert _sandbox_processes() == []


def test_feedback_has_no_solution_code_no_hidden_values_and_stays_small(graded):
    out = graded["paths"]["out"]
    solution_lines = [ln.strip() for src in synth.solution_cells(corpus.SOLUTION).values() for ln in src.split("\n")
                      if ln.strip().startswith("return")]
    assert solution_lines
    for path in list((out / "feedback").iterdir()) + list((out / "results").iterdir()):
        assert path.stat().st_size < 256 * 1024, path
        text = path.read_text(encoding="utf-8")
        for line in solution_lines:
            assert line not in text, (path, line)
    for res in graded["summary"]["results"].values():
        for c in res["checks"]:
            if c["hidden"]:
                assert "equal to" not in c["message"], c["message"]
    assert (out / "grades.csv").stat().st_size < 256 * 1024


def test_gradebook_and_csv_agree(graded):
    import csv

    from nbgrader.api import Gradebook

    out = graded["paths"]["out"]
    rows = {r["student_id"]: float(r["score"]) for r in csv.DictReader(open(out / "grades.csv", encoding="utf-8"))}
    with Gradebook(f"sqlite:///{out / 'gradebook.db'}") as gb:
        book = {s.student.id: s.score for s in gb.assignment_submissions(corpus.LAB)}
    assert rows == book and set(rows) == set(graded["cases"])
    json.dumps(rows)  # every id is plain data
