"""A whole term of lab1 with nbgrader's own commands and a local exchange (issue 13, "done when").

release (``course release`` records the lab in the course gradebook) -> ``nbgrader release_assignment`` ->
three students fetch and submit (alice on time with a written answer, carol submits twice, bob after
the due date) -> ``nbgrader collect`` -> ``course grade`` -> resubmission collected with ``--update``
and regraded -> formgrader's API on a loopback port: autograded scores, the submission page, the
manual cell, a manual score and a comment -> ``nbgrader export`` with timestamps and the late penalty
-> ``nbgrader generate_feedback``, ``release_feedback`` and each student's ``fetch_feedback``.
"""
import csv
import datetime as dt
import html
import json
import os
import re
import socket
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

import nbformat
import pytest

from autograder import release, synth
from course import nbcells

KIT = Path(__file__).resolve().parent.parent.parent
BIN = Path(sys.executable).parent
LAB = "lab1"
COURSE = "feedback-control"
WRITTEN = "written_settling"
ANSWER = "The slow real pole sits closer to the origin than the double pole at critical damping."


def _free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Term:
    """The instructor's course folder, the exchange and three students' home folders, under ``tmp``."""

    def __init__(self, tmp):
        self.tmp = tmp
        self.course = tmp / "course"
        self.exchange = tmp / "exchange"
        self.course.mkdir()
        self.exchange.mkdir()
        (self.course / "nbgrader_config.py").write_text(
            f"load_subconfig({str(KIT / 'course' / 'nbgrader_config.py')!r})\n"
            f"c.CourseDirectory.root = {str(self.course)!r}\n"
            f"c.Exchange.root = {str(self.exchange)!r}\n"
            "c.LateSubmissionPlugin.penalty_method = 'zero'\n")
        self.log = []

    def _env(self, user, home):
        home.mkdir(parents=True, exist_ok=True)
        env = {k: v for k, v in os.environ.items() if not k.startswith(("JUPYTER", "NBGRADER", "COURSE_"))}
        env.update(USER=user, LOGNAME=user, HOME=str(home), JUPYTER_CONFIG_DIR=str(home / ".jupyter"),
                   JUPYTER_RUNTIME_DIR=str(home / ".runtime"), JUPYTER_DATA_DIR=str(home / ".data"),
                   PATH=str(BIN) + os.pathsep + os.environ.get("PATH", ""), MPLBACKEND="Agg")
        return env

    def instructor(self, *args, check=True):
        env = self._env("instructor", self.tmp / "home-instructor")
        env["NBGRADER_COURSE_ROOT"] = str(self.course)
        return self._run([str(BIN / "nbgrader"), *args], self.course, env, check)

    def student(self, name, *args):
        home = self.tmp / f"home-{name}"
        # one Unix account plays three students: each has its own home (nbgrader's submission cache)
        # and its id in nbgrader's configuration (CourseDirectory.student_id), as on a shared hub
        return self._run([str(BIN / "nbgrader"), *args, f"--Exchange.root={self.exchange}",
                          f"--CourseDirectory.course_id={COURSE}", f"--CourseDirectory.student_id={name}"],
                         home, self._env(name, home), True)

    def _run(self, cmd, cwd, env, check):
        proc = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True, timeout=300)
        shown = " ".join(cmd).replace(str(BIN) + "/", ".venv/bin/").replace(str(self.tmp), "$TERM")
        self.log.append((f"({Path(cwd).name}) {shown}", proc.returncode, (proc.stdout + proc.stderr)[-600:]))
        if check and proc.returncode != 0:
            raise AssertionError(f"{cmd} failed ({proc.returncode}):\n{proc.stdout}\n{proc.stderr}")
        return proc

    def work(self, name, notebook):
        path = self.tmp / f"home-{name}" / LAB / f"{LAB}.ipynb"
        path.write_text(nbformat.writes(notebook), encoding="utf-8")


def _answer(nb, text):
    nb = nbformat.reads(nbformat.writes(nb), as_version=4)
    for cell in nb.cells:
        if nbcells.grade_id(cell) == WRITTEN:
            cell.source = cell.source.replace("YOUR ANSWER HERE", text)
            return nb
    raise AssertionError(f"{LAB} has no written-answer cell {WRITTEN}")


class Formgrader:
    """A Jupyter server with nbgrader's formgrader on a loopback port, started and stopped by the test."""

    def __init__(self, term):
        self.port, self.token = _free_port(), "term-test-token"
        env = term._env("instructor", term.tmp / "home-instructor")
        env["NBGRADER_COURSE_ROOT"] = str(term.course)
        self.proc = subprocess.Popen(
            [str(BIN / "jupyter"), "server", "--no-browser", "--ip=127.0.0.1", f"--port={self.port}",
             "--ServerApp.port_retries=0", f"--IdentityProvider.token={self.token}",
             *(["--allow-root"] if os.geteuid() == 0 else []),
             f"--ServerApp.root_dir={term.course}"],
            cwd=term.course, env=env, stdout=subprocess.DEVNULL, stderr=open(term.tmp / "server.log", "wb"))
        for _ in range(600):
            try:
                self.get("/api/status")
                return
            except OSError:
                if self.proc.poll() is not None:
                    raise AssertionError((term.tmp / "server.log").read_text()[-3000:])
                time.sleep(0.2)
        raise AssertionError("the Jupyter server did not start")

    def request(self, path, method="GET", body=None, raw=False):
        req = urllib.request.Request(f"http://127.0.0.1:{self.port}{path}", method=method,
                                     data=None if body is None else json.dumps(body).encode(),
                                     headers={"Authorization": f"token {self.token}"})
        with urllib.request.urlopen(req, timeout=120) as resp:
            data = resp.read().decode()
        return data if raw else json.loads(data)

    def get(self, path, **kw):
        return self.request(path, **kw)

    def stop(self):
        self.proc.terminate()
        try:
            self.proc.wait(timeout=30)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()


def _course_grade(term, capsys):
    from coursekit.cli import main

    rc = main(["grade", LAB, str(term.course / "submitted"), "--out", str(term.course / "grades" / LAB),
               "--jobs", "2", "--quiet"])
    out = capsys.readouterr().out
    term.log.append(("course grade", rc, out.strip()[-400:]))
    assert rc == 0, out
    return out


@pytest.mark.slow
def test_a_term_with_nbgrader(tmp_path, capsys):
    term = Term(tmp_path)
    released_nb, solution_nb = synth.load_lab(KIT, LAB)
    gids = sorted(synth.solution_cells(solution_nb))
    full = synth.fill(released_nb, solution_nb)
    partial = synth.fill(released_nb, solution_nb, gids[:1])

    # instructor: course release records lab1 in the course gradebook; nbgrader releases it to the exchange
    release.release(KIT, [LAB], labs_dir=term.course / "labs", dist=False, gradebook=term.course / "gradebook.db",
                    log=lambda *a: None)
    term.instructor("release_assignment", LAB)
    for name in ("alice", "bob", "carol"):
        term.student(name, "fetch_assignment", LAB)
    term.work("alice", _answer(full, ANSWER))
    term.student("alice", "submit", LAB)
    term.work("carol", partial)
    term.student("carol", "submit", LAB)
    term.instructor("collect", LAB)
    collected = sorted(p.name for p in (term.course / "submitted").iterdir())
    assert collected == ["alice", "carol"], term.log
    first = _course_grade(term, capsys)
    assert "graded 2 (2 new)" in first

    # carol resubmits before the due date; bob submits after it
    term.work("carol", full)
    term.student("carol", "submit", LAB)
    due = dt.datetime.now(dt.timezone.utc)
    term.instructor("db", "assignment", "add", LAB, f"--duedate={due.isoformat()}")
    term.work("bob", partial)
    term.student("bob", "submit", LAB)
    term.instructor("collect", "--update", LAB)
    second = _course_grade(term, capsys)
    assert "graded 2 (1 changed submission, 1 new), 1 unchanged" in second
    results = {r["student_id"]: r for r in csv.DictReader(open(term.course / "grades" / LAB / "grades.csv"))}
    auto_max = float(results["alice"]["max_score"])
    assert {s: float(r["score"]) for s, r in results.items()} == {
        "alice": auto_max, "carol": auto_max, "bob": float(results["bob"]["score"])}
    bob_score = float(results["bob"]["score"])
    assert 0 < bob_score < auto_max
    for sid in ("alice", "bob", "carol"):
        assert (term.course / "autograded" / sid / LAB / f"{LAB}.ipynb").is_file()
        assert (term.course / "autograded" / sid / LAB / "submission_secret.txt").is_file()

    # formgrader reads what course grade wrote
    server = Formgrader(term)
    try:
        subs = {s["student"]: s for s in server.get(f"/formgrader/api/submissions/{LAB}")}
        assert all(subs[s]["autograded"] for s in ("alice", "bob", "carol"))
        written_max = 2.0
        assert subs["alice"]["max_score"] == auto_max + written_max
        assert subs["alice"]["score"] == auto_max and subs["bob"]["score"] == bob_score
        assert subs["alice"]["needs_manual_grade"] and not subs["carol"]["needs_manual_grade"]
        nbs = {n["student"]: n for n in server.get(f"/formgrader/api/submitted_notebooks/{LAB}/{LAB}")}
        page = server.get(f"/formgrader/submissions/{nbs['alice']['id']}", raw=True)
        assert ANSWER in page and "your inputs" in page
        grades = {g["name"]: g for g in server.get(f"/formgrader/api/grades?submission_id={nbs['alice']['id']}")}
        assert grades[WRITTEN]["needs_manual_grade"] and grades[WRITTEN]["max_score"] == written_max
        server.request(f"/formgrader/api/grade/{grades[WRITTEN]['id']}", "PUT", {"manual_score": 1.5})
        comments = {c["name"]: c for c in server.get(f"/formgrader/api/comments?submission_id={nbs['alice']['id']}")}
        server.request(f"/formgrader/api/comment/{comments[WRITTEN]['id']}", "PUT",
                       {"manual_comment": "Right pole, say why it is slow."})
        subs = {s["student"]: s for s in server.get(f"/formgrader/api/submissions/{LAB}")}
        assert subs["alice"]["score"] == auto_max + 1.5 and not subs["alice"]["needs_manual_grade"]
    finally:
        server.stop()

    # nbgrader's export: timestamps, due date and the late penalty
    term.instructor("export", "--to=export.csv")
    rows = {r["student_id"]: r for r in csv.DictReader(open(term.course / "export.csv"))}
    assert {s: float(r["max_score"]) for s, r in rows.items()} == dict.fromkeys(rows, auto_max + written_max)
    assert float(rows["alice"]["raw_score"]) == auto_max + 1.5 and float(rows["alice"]["late_submission_penalty"]) == 0
    assert float(rows["carol"]["score"]) == auto_max
    assert float(rows["bob"]["raw_score"]) == bob_score and float(rows["bob"]["late_submission_penalty"]) == bob_score
    assert float(rows["bob"]["score"]) == 0
    # course grade's LMS sheet (written before the manual grading above) gives nbgrader's scores too
    lines = (term.course / "grades-lms.csv").read_text().splitlines()
    sheet = {r["SIS Login ID"]: r for r in csv.DictReader(lines[:1] + lines[2:])}
    assert float(sheet["bob"][LAB]) == 0 and float(sheet["carol"][LAB]) == auto_max
    stamps = {s: dt.datetime.fromisoformat(rows[s]["timestamp"]).replace(tzinfo=dt.timezone.utc) for s in rows}
    assert stamps["alice"] < stamps["carol"] < due < stamps["bob"]

    # feedback, through the exchange, to each student: nbgrader's pages from the autograded notebooks
    term.instructor("generate_feedback", LAB)
    term.instructor("release_feedback", LAB)
    for name in ("alice", "bob", "carol"):
        term.student(name, "fetch_feedback", LAB)
        pages = list((tmp_path / f"home-{name}" / LAB / "feedback").glob(f"*/{LAB}.html"))
        assert len(pages) == 1, f"{name} fetched {pages}"
        text = html.unescape(re.sub(r"<[^>]+>", "", pages[0].read_text(encoding="utf-8")))
        assert "closed_loop_tf(): your inputs" in text and "def closed_loop_tf" in text
        if name == "bob":
            assert "not yet done" in text
        if name == "alice":
            assert ANSWER in text and "Right pole, say why it is slow." in text
    (tmp_path / "term-log.txt").write_text("\n".join(f"$ {cmd}\n  rc {rc}: {out}" for cmd, rc, out in term.log))
