"""Tests of batch grading: layouts, outputs (csv, results, feedback, gradebook), resume, dask scale-out."""
import csv
import json
import subprocess
import sys
from pathlib import Path

import pytest

from autograder import batch, synth
from autograder.sandbox import Limits

TOY = Path(__file__).parent / "fixtures" / "toycourse"
LIMITS = Limits(cell_timeout=2, call_timeout=2, notebook_timeout=20, submission_timeout=60)
ODD_ID = "o'brien \"$(touch pwned)\" `id` Δημήτρης <b>"


@pytest.fixture(scope="module")
def submissions(tmp_path_factory):
    released, solution = synth.load_lab(TOY, "toylab")
    folder = tmp_path_factory.mktemp("submissions")
    nbs = {"ana": synth.fill(released, solution), "ben": synth.fill(released, solution, ["dc_gain"]),
           ODD_ID: released}
    for sid, nb in nbs.items():
        (folder / sid / "toylab").mkdir(parents=True)
        (folder / sid / "toylab" / "toylab.ipynb").write_bytes(synth.to_bytes(nb))
    (folder / "flat-carl.ipynb").write_bytes(b'{"nbformat": 4, "cells": [')
    (folder / "nobody" / "toylab").mkdir(parents=True)   # a student folder without a notebook
    (folder / "other" / "lab9").mkdir(parents=True)      # another lab: ignored
    return folder


EXPECTED = {"ana": (6.0, "graded"), "ben": (3.0, "graded"), ODD_ID: (0.0, "graded"), "flat-carl": (0.0, "invalid"),
            "nobody": (0.0, "invalid")}


def test_list_submissions(submissions):
    found = dict(batch.list_submissions(submissions, "toylab"))
    assert set(found) == set(EXPECTED)
    assert found["nobody"] is None and found["flat-carl"].name == "flat-carl.ipynb"


def test_batch_outputs_and_resume(submissions, tmp_path):
    out = tmp_path / "out"
    summary = batch.grade_batch("toylab", submissions, out, root=TOY, jobs=2, limits=LIMITS, progress=False,
                                log=lambda *a: None)
    assert summary["graded"] == len(EXPECTED)
    rows = {r["student_id"]: r for r in csv.DictReader(open(out / "grades.csv", encoding="utf-8"))}
    assert {k: (float(r["score"]), r["status"]) for k, r in rows.items()} == EXPECTED
    assert set(batch.CSV_COLUMNS) <= set(next(iter(rows.values())))
    for sid in EXPECTED:
        rec = json.loads((out / "results" / f"{sid}.json").read_text(encoding="utf-8"))
        assert rec["student_id"] == sid and rec["max_score"] == 6.0
        page = (out / "feedback" / f"{sid}.html").read_text(encoding="utf-8")
        assert "<b>" not in page.replace("<body>", "")  # the odd id is escaped, not markup
    assert "not yet done" in rows[ODD_ID]["message"] and "no notebook" in rows["nobody"]["message"]
    assert not (tmp_path / "pwned").exists() and not Path("pwned").exists()
    # nbgrader's own export sees the scores
    exe = Path(sys.executable).with_name("nbgrader")
    subprocess.run([str(exe), "export", f"--db=sqlite:///{out / 'gradebook.db'}", f"--to={out / 'export.csv'}"],
                   check=True, capture_output=True, cwd=tmp_path)
    exported = {r["student_id"]: float(r["score"]) for r in csv.DictReader(open(out / "export.csv", encoding="utf-8"))}
    assert exported == {k: v[0] for k, v in EXPECTED.items()}
    # a second run resumes: nothing is graded again, files are unchanged
    before = {p.name: p.read_bytes() for p in (out / "results").iterdir()}
    again = batch.grade_batch("toylab", submissions, out, root=TOY, jobs=2, limits=LIMITS, progress=False,
                              log=lambda *a: None)
    assert again["graded"] == 0 and again["skipped"] == len(EXPECTED)
    assert {p.name: p.read_bytes() for p in (out / "results").iterdir()} == before


def test_a_gradebook_that_cannot_be_written_is_said_loudly_and_loses_no_result(submissions, tmp_path, capsys):
    import sqlite3

    from autograder import nbgrader_db
    from coursekit.cli import main

    out = tmp_path / "out"
    out.mkdir()
    nbgrader_db.open_gradebook(out / "gradebook.db").close()
    conn = sqlite3.connect(out / "gradebook.db")
    conn.execute("UPDATE alembic_version SET version_num = 'aaaa'")  # another nbgrader's schema
    conn.commit()
    conn.close()
    argv = ["grade", "toylab", str(submissions), "--out", str(out), "--root", str(TOY), "--jobs", "2", "--quiet"]
    assert main(argv) == 1
    said = capsys.readouterr().out
    assert "the gradebook" in said and "was not updated" in said and "nbgrader db upgrade" in said
    rows = {r["student_id"]: r for r in csv.DictReader(open(out / "grades.csv", encoding="utf-8"))}
    assert {k: float(r["score"]) for k, r in rows.items()} == {k: v[0] for k, v in EXPECTED.items()}
    assert (out / "report.md").is_file() and len(list((out / "results").iterdir())) == len(EXPECTED)
    # the gradebook fixed (here: a new one), the same command records every result and grades nothing again
    (out / "gradebook.db").unlink()
    assert main(argv) == 0
    assert "5 of 5 submissions unchanged" in capsys.readouterr().out
    conn = nbgrader_db.open_gradebook(out / "gradebook.db")
    scores = {sid: raw for (_lab, sid), (raw, _pen) in nbgrader_db.submission_scores(conn).items()}
    conn.close()
    assert scores == {k: v[0] for k, v in EXPECTED.items()}


def test_dask_local_cluster_gives_the_same_grades(submissions, tmp_path):
    distributed = pytest.importorskip("dask.distributed")
    from autograder.grading import close_cached_graders

    with distributed.LocalCluster(n_workers=1, threads_per_worker=2, processes=False, protocol="tcp",
                                  host="127.0.0.1", scheduler_port=0, dashboard_address=None) as cluster:
        try:
            summary = batch.grade_batch("toylab", submissions, tmp_path / "out", root=TOY, limits=LIMITS,
                                        scheduler=cluster.scheduler_address, progress=False, log=lambda *a: None)
        finally:
            close_cached_graders()
    got = {sid: (r["score"], r["status"]) for sid, r in summary["results"].items()}
    assert got == EXPECTED
