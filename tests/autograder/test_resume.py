"""Regression tests of silent wrong grades (issue 13, items 1-4): resubmissions and changed checks are
regraded, two dask runs never swap results, wrong folders are refused, a failing worker costs only its tasks."""
import shutil
import threading
from pathlib import Path

import pytest

from autograder import batch, discovery, gradebook, resume, synth
from autograder.sandbox import Limits

TOY = Path(__file__).parent / "fixtures" / "toycourse"
LIMITS = Limits(cell_timeout=2, call_timeout=2, notebook_timeout=20, submission_timeout=60)
RELEASED, SOLUTION = synth.load_lab(TOY, "toylab")
FULL = synth.fill(RELEASED, SOLUTION)
PARTIAL = synth.fill(RELEASED, SOLUTION, ["dc_gain"])
QUIET = dict(progress=False, log=lambda *a: None, limits=LIMITS)


def _put(folder, sid, nb, lab="toylab", stamp=None):
    d = folder / sid / lab
    d.mkdir(parents=True, exist_ok=True)
    (d / f"{lab}.ipynb").write_bytes(synth.to_bytes(nb))
    if stamp:
        (d / "timestamp.txt").write_text(stamp)


def _scores(summary):
    return {sid: r["score"] for sid, r in summary["results"].items()}


@pytest.fixture
def toy_copy(tmp_path):
    root = tmp_path / "course"
    shutil.copytree(TOY, root)
    return root


def test_resubmission_and_changed_checks_are_regraded(toy_copy, tmp_path):
    subs, out = tmp_path / "submitted", tmp_path / "out"
    _put(subs, "alice", FULL)
    _put(subs, "bob", PARTIAL, stamp="2026-01-10 10:00:00.000000 UTC")
    first = batch.grade_batch("toylab", subs, out, root=toy_copy, jobs=1, **QUIET)
    assert _scores(first) == {"alice": 6.0, "bob": 3.0}
    # bob resubmits (nbgrader collect --update brings a new notebook and timestamp)
    _put(subs, "bob", FULL, stamp="2026-01-11 10:00:00.000000 UTC")
    second = batch.grade_batch("toylab", subs, out, root=toy_copy, jobs=1, **QUIET)
    assert _scores(second) == {"alice": 6.0, "bob": 6.0}
    assert first["reasons"] == {"new": 2}
    assert second["reasons"] == {"changed submission": 1} and second["skipped"] == 1
    assert second["results"]["bob"]["timestamp"] == "2026-01-11 10:00:00.000000 UTC"
    # unchanged: nothing is graded
    third = batch.grade_batch("toylab", subs, out, root=toy_copy, jobs=1, **QUIET)
    assert third["graded"] == 0 and third["skipped"] == 2
    # a check is edited: every submission is graded again
    checks = toy_copy / "autograder" / "checks" / "toylab.py"
    checks.write_text(checks.read_text() + "\n# edited\n")
    fourth = batch.grade_batch("toylab", subs, out, root=toy_copy, jobs=1, **QUIET)
    assert fourth["reasons"] == {"changed checks": 2}
    # explicit regrading
    assert batch.grade_batch("toylab", subs, out, root=toy_copy, jobs=1, students=["alice"], **QUIET)["reasons"] \
        == {"forced": 1}
    assert batch.grade_batch("toylab", subs, out, root=toy_copy, jobs=1, force=True, **QUIET)["reasons"] \
        == {"forced": 2}


def test_gradebook_refuses_a_score_above_the_maximum(tmp_path):
    spec = ("toylab", [("test_dc_gain", 3.0, ["dc_gain"])], [])
    rec = {"student_id": "bob", "lab": "toylab", "checks": [
        {"functions": ["dc_gain"], "points": 2.0}, {"functions": ["dc_gain"], "points": 2.0}]}
    with pytest.raises(gradebook.GradebookError, match="4 of 3"):
        gradebook.sync_gradebook(tmp_path / "gradebook.db", "toylab", {"bob": rec}, spec)


def test_result_for_another_submission_is_rejected():
    assert batch._mismatch({"student_id": "s000", "lab": "toylab", "checks_version": "v"}, "alice", "toylab", "v")
    assert batch._mismatch({"student_id": "alice", "lab": "lab1", "checks_version": "v"}, "alice", "toylab", "v")
    assert batch._mismatch({"student_id": "alice", "lab": "toylab", "checks_version": "old"}, "alice", "toylab", "v")
    assert batch._mismatch({"student_id": "alice", "lab": "toylab", "checks_version": "v"}, "alice", "toylab",
                           "v") is None


def test_wrong_folders_are_refused(tmp_path):
    subs = tmp_path / "submitted"
    _put(subs, "bob", FULL)
    _put(subs, "carl", PARTIAL)
    out = tmp_path / "out"
    with pytest.raises(discovery.SubmissionLayoutError, match="ONE student's folder"):
        batch.grade_batch("toylab", subs / "bob", out, root=TOY, **QUIET)
    with pytest.raises(discovery.SubmissionLayoutError, match="ONE student's toylab folder"):
        batch.grade_batch("toylab", subs / "bob" / "toylab", out, root=TOY, **QUIET)
    with pytest.raises(discovery.SubmissionLayoutError, match=r"found work for toylab \(2 students\)"):
        discovery.find_submissions(subs, "lab2", TOY)
    # one --out for two labs
    resume.claim_out(out, "toylab")
    with pytest.raises(resume.OutFolderError, match="holds results of toylab"):
        resume.claim_out(out, "lab2")


def test_misnamed_notebook_is_reported(tmp_path):
    subs = tmp_path / "submitted"
    (subs / "dana" / "toylab").mkdir(parents=True)
    (subs / "dana" / "toylab" / "Untitled.ipynb").write_bytes(synth.to_bytes(FULL))
    notes = []
    summary = batch.grade_batch("toylab", subs, tmp_path / "out", root=TOY, jobs=1, progress=False,
                                log=notes.append, limits=LIMITS)
    assert summary["results"]["dana"]["score"] == 6.0
    assert any("Untitled.ipynb" in n and "no toylab.ipynb" in n for n in notes)


def test_unknown_lab_lists_the_labs(capsys, tmp_path):
    from coursekit.cli import main

    assert main(["grade", "nolab", str(tmp_path), "--out", str(tmp_path / "o"), "--root", str(TOY)]) == 2
    assert "the labs are: toylab" in capsys.readouterr().out


@pytest.fixture(scope="module")
def cluster():
    distributed = pytest.importorskip("dask.distributed")
    from autograder.grading import close_cached_graders

    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False, protocol="tcp",
                                  host="127.0.0.1", scheduler_port=0, dashboard_address=None) as c:
        try:
            yield c
        finally:
            close_cached_graders()


def test_two_runs_on_one_scheduler_get_their_own_results(cluster, tmp_path):
    runs = {"a": {"alice": FULL, "bob": RELEASED, "carol": PARTIAL},
            "b": {"alice": RELEASED, "bob": FULL, "carol": FULL}}
    want = {"a": {"alice": 6.0, "bob": 0.0, "carol": 3.0}, "b": {"alice": 0.0, "bob": 6.0, "carol": 6.0}}
    got, errors = {}, []
    for name, nbs in runs.items():
        for sid, nb in nbs.items():
            _put(tmp_path / name / "submitted", sid, nb)
    start = threading.Barrier(2)

    def run(name):
        try:
            start.wait()
            got[name] = _scores(batch.grade_batch("toylab", tmp_path / name / "submitted", tmp_path / name / "out",
                                                  root=TOY, scheduler=cluster.scheduler_address, **QUIET))
        except Exception as exc:  # pragma: no cover - reported below
            errors.append(exc)

    threads = [threading.Thread(target=run, args=(n,)) for n in runs]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors
    assert got == want


class _BlindWorkerCache(dict):
    """The graders' cache of a dask worker process, seen from a worker whose kit has no checks for the lab."""

    def __init__(self, bad):
        super().__init__()
        self.bad, self.seen = bad, []

    def get(self, key, default=None):
        from distributed import get_worker

        if get_worker().address == self.bad:
            self.seen.append(key)
            raise LookupError("no checks for toylab (looked for /elsewhere/autograder/checks/toylab.py)")
        return super().get(key, default)


def test_a_failing_worker_costs_only_its_tasks(cluster, tmp_path, monkeypatch):
    from autograder import grading

    cache = _BlindWorkerCache(sorted(cluster.scheduler_info["workers"])[0])
    monkeypatch.setattr(grading, "_GRADERS", cache)
    subs = tmp_path / "submitted"
    nbs = {f"s{i}": (FULL if i % 2 else PARTIAL) for i in range(6)}
    for sid, nb in nbs.items():
        _put(subs, sid, nb)
    try:
        summary = batch.grade_batch("toylab", subs, tmp_path / "out", root=TOY, scheduler=cluster.scheduler_address,
                                    **QUIET)
    finally:
        for g in list(cache.values()):
            g.close()
    assert _scores(summary) == {sid: (6.0 if nb is FULL else 3.0) for sid, nb in nbs.items()}
    assert {r["status"] for r in summary["results"].values()} == {"graded"}
    assert cache.seen, "the failing worker got no task: the test proved nothing"


def test_grades_csv_is_written_while_grading(tmp_path, monkeypatch):
    subs = tmp_path / "submitted"
    _put(subs, "alice", FULL)
    _put(subs, "bob", PARTIAL)
    sizes = []
    real = batch.write_grades_csv

    def spy(out, results):
        sizes.append(len(results))
        real(out, results)

    monkeypatch.setattr(batch, "write_grades_csv", spy)
    batch.grade_batch("toylab", subs, tmp_path / "out", root=TOY, jobs=1, **QUIET)
    assert 1 in sizes, sizes  # a crash after the first result leaves that row in grades.csv, not only the header
