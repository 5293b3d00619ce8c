"""``autograder.nbgrader_db``: the tables, rows and scores are nbgrader's own, read back through nbgrader's API."""
import csv
import datetime as dt
import sqlite3

import nbgrader.api
import pytest
from nbgrader.api import Gradebook
from nbgrader.plugins import CsvExportPlugin
from nbgrader.utils import parse_utc
from traitlets.config import Config

from autograder import gradebook, lms, nbgrader_db

# nbgrader's own Gradebook reads its schema version in this process (its way runs an `alembic` script)
nbgrader.api.get_alembic_version = nbgrader_db.installed_revision

NB = "lab.ipynb"


def _master(db):
    conn = sqlite3.connect(db)
    try:
        return [(kind, name, table, " ".join((sql or "").split()))
                for kind, name, table, sql in conn.execute("SELECT type, name, tbl_name, sql FROM sqlite_master "
                                                           "ORDER BY rowid")]
    finally:
        conn.close()


def test_a_new_gradebook_has_the_tables_and_version_nbgrader_creates(tmp_path):
    Gradebook(f"sqlite:///{tmp_path / 'theirs.db'}", "c1").close()
    nbgrader_db.open_gradebook(tmp_path / "ours.db", "c1").close()
    assert _master(tmp_path / "ours.db") == _master(tmp_path / "theirs.db")
    for name in ("ours.db", "theirs.db"):
        conn = sqlite3.connect(tmp_path / name)
        assert conn.execute("SELECT * FROM alembic_version").fetchall() == [(nbgrader_db.SCHEMA_REVISION,)]
        assert conn.execute("SELECT * FROM course").fetchall() == [("c1",)]
        conn.close()


def test_a_gradebook_of_another_schema_is_refused_and_left_as_it_was(tmp_path):
    db = tmp_path / "gradebook.db"
    nbgrader_db.open_gradebook(db).close()
    conn = sqlite3.connect(db)
    conn.execute("UPDATE alembic_version SET version_num = 'aaaa'")
    conn.commit()
    conn.close()
    before = db.read_bytes()
    with pytest.raises(nbgrader_db.SchemaError, match="nbgrader db upgrade"):
        gradebook.GradebookWriter(db, "lab", (NB, [("a", 2, ["f"])], []))
    assert db.read_bytes() == before
    other = tmp_path / "other.db"
    conn = sqlite3.connect(other)
    conn.execute("CREATE TABLE notes (x TEXT)")
    conn.commit()
    conn.close()
    with pytest.raises(nbgrader_db.SchemaError, match="no table student"):
        nbgrader_db.open_gradebook(other)


@pytest.mark.parametrize("text", ["2026-01-02 12:00:00 UTC", "2026-01-02 12:00:00.123456 UTC",
                                  "2026-01-02 12:00:00 -0800", "2026-01-02 12:00:00 America/Chicago",
                                  "2026-01-02 12:00:00 +0530", "2026-01-02T12:00:00+02:00",
                                  "2026-01-02 12:00:00", "2026-01-02T12:00:00Z", "Jan 2 2026 1:00 PM"])
def test_timestamps_are_read_as_nbgrader_reads_them(text):
    assert nbgrader_db.parse_utc(text) == parse_utc(text)


def test_an_unreadable_timestamp_is_none():
    assert nbgrader_db.parse_utc("not a time") is None and nbgrader_db.parse_utc("") is None


def _course(tmp_path):
    """A gradebook nbgrader made: a due date, a task cell, two notebooks (only one is the kit's)."""
    db = tmp_path / "gradebook.db"
    with Gradebook(f"sqlite:///{db}") as gb:
        gb.update_or_create_assignment("lab", duedate="2026-01-01 12:00:00 UTC")
        gb.update_or_create_notebook(NB, "lab")
        gb.update_or_create_notebook("extra.ipynb", "lab")
        gb.update_or_create_task_cell("t", NB, "lab", max_score=1.5, cell_type="markdown")
        gb.update_or_create_grade_cell("x", "extra.ipynb", "lab", max_score=4.0, cell_type="code")
        gb.update_or_create_assignment("other")
    return db


def _result(sid, points, stamp=None, answers=None):
    return {"student_id": sid, "checks": [{"functions": [n], "points": p} for n, p in points.items()],
            "answers": answers or {}, "timestamp": stamp}


def test_rows_and_scores_equal_what_nbgrader_reads(tmp_path):
    db = _course(tmp_path)
    spec = (NB, [("a", 2, ["f"]), ("b", 3, ["g"])], [("w", 2, "markdown")])
    config = Config()
    config.LateSubmissionPlugin.penalty_method = "zero"
    results = {"early": _result("early", {"f": 2.0, "g": 1.0}, "2026-01-01 10:00:00 UTC", {"w": "an answer"}),
               "late": _result("late", {"f": 2.0}, "2026-01-01 13:00:00 America/Los_Angeles"),
               "nostamp": _result("nostamp", {"g": 3.0})}
    gradebook.sync_gradebook(db, "lab", results, spec, config=config)
    with Gradebook(f"sqlite:///{db}") as gb:
        # a person's work in formgrader: a manual score with extra credit, an extension
        gb.find_grade("w", NB, "lab", "early").manual_score = 1.0
        gb.find_grade("a", NB, "lab", "early").extra_credit = 0.5
        gb.find_submission("lab", "nostamp").extension = dt.timedelta(hours=5)
        gb.find_submission("lab", "late").extension = dt.timedelta(minutes=30)
        gb.db.commit()
    # graded again: "late" is still late with its 30 minutes, its penalty computed anew
    gradebook.sync_gradebook(db, "lab", {"late": results["late"]}, spec, config=config)
    conn = nbgrader_db.open_gradebook(db)
    ours = nbgrader_db.submission_scores(conn)
    maxima = nbgrader_db.assignment_max_scores(conn)
    with Gradebook(f"sqlite:///{db}") as gb:
        assert maxima == {a.name: a.max_score for a in gb.assignments}
        for sid in results:
            sub = gb.find_submission("lab", sid)
            assert ours[("lab", sid)] == (sub.score, sub.late_submission_penalty)
            assert nbgrader_db.seconds_late(conn, sub.id) == sub.total_seconds_late
            for nb in sub.notebooks:
                assert nbgrader_db.notebook_score(conn, nb.id) == nb.score
            # every cell of both notebooks has its rows, as add_submission makes them
            got = sorted((g.notebook.name, g.name) for nb in sub.notebooks for g in nb.grades)
            assert got == [("extra.ipynb", "x"), (NB, "a"), (NB, "b"), (NB, "t"), (NB, "w")]
        late = gb.find_submission("lab", "late")
        assert late.total_seconds_late > 0 and late.late_submission_penalty == late.score == 2.0
        assert gb.find_submission("lab", "early").score == 2.5 + 1.0 + 1.0
        assert gb.find_submission("lab", "nostamp").timestamp is None
        stamp = gb.find_submission("lab", "late").timestamp
        assert stamp == dt.datetime(2026, 1, 1, 21, 0)
    conn.close()


def test_the_lms_sheet_takes_the_late_penalty_off_as_nbgrader_export_does(tmp_path):
    db = _course(tmp_path)
    spec = (NB, [("a", 2, ["f"])], [])
    config = Config()
    config.LateSubmissionPlugin.penalty_method = "zero"
    gradebook.sync_gradebook(db, "lab", {"ontime": _result("ontime", {"f": 2.0}, "2026-01-01 11:00:00 UTC"),
                                         "late": _result("late", {"f": 2.0}, "2026-01-02 11:00:00 UTC")},
                             spec, config=config)
    sheet = {r["SIS Login ID"]: r for r in csv.DictReader(
        lms.write_lms_csv(db, tmp_path / "lms.csv").read_text().splitlines()[:1]
        + lms.write_lms_csv(db, tmp_path / "lms.csv").read_text().splitlines()[2:])}
    export = tmp_path / "export.csv"
    plugin = CsvExportPlugin(to=str(export))
    with Gradebook(f"sqlite:///{db}") as gb:
        plugin.export(gb)
    theirs = {(r["assignment"], r["student_id"]): float(r["score"]) for r in csv.DictReader(export.open())}
    assert theirs[("lab", "late")] == 0.0 and theirs[("lab", "ontime")] == 2.0
    for sid in ("ontime", "late"):
        assert float(sheet[sid]["lab"]) == theirs[("lab", sid)]
    assert sheet["late"]["other"] == "" and float(sheet["late"]["Total"]) == 0.0
