"""``autograder.gradebook.GradebookWriter``: the rows nbgrader's own queries read back."""
import nbgrader.api
from nbgrader.api import Gradebook
from traitlets.config import Config

from autograder import gradebook, nbgrader_db

NB = "lab.ipynb"

# the tests open gradebooks with nbgrader's own class too: its schema version is read in this
# process (nbgrader's way runs an `alembic` script, not on PATH under pytest)
nbgrader.api.get_alembic_version = nbgrader_db.installed_revision


def _result(sid, points, answers=None, timestamp=None):
    checks = [{"functions": [name], "points": p} for name, p in points.items()]
    return {"student_id": sid, "checks": checks, "answers": answers or {}, "timestamp": timestamp}


def _scores(db, sid):
    with Gradebook(f"sqlite:///{db}") as gb:
        nb = gb.find_submission_notebook(NB, "lab", sid)
        return ({g.name: (g.auto_score, g.manual_score, g.needs_manual_grade) for g in nb.grades},
                {c.name: c.auto_comment for c in nb.comments}, nb.score, nb.late_submission_penalty)


def test_a_cell_added_after_the_first_grading_gets_its_row(tmp_path):
    db = tmp_path / "gradebook.db"
    gradebook.sync_gradebook(db, "lab", {"s1": _result("s1", {"f": 2.0})}, (NB, [("a", 2, ["f"])], []))
    later = (NB, [("a", 2, ["f"]), ("b", 3, ["g"])], [("w", 1, "markdown")])
    gradebook.sync_gradebook(db, "lab", {"s1": _result("s1", {"f": 1.0, "g": 3.0}, {"w": "my answer"})}, later)
    grades, comments, score, _ = _scores(db, "s1")
    assert grades["a"] == (1.0, None, False) and grades["b"] == (3.0, None, False)
    assert grades["w"] == (None, None, True) and comments["w"] is None and score == 4.0


def test_a_manual_score_stays_and_is_marked_for_review_when_regraded(tmp_path):
    db = tmp_path / "gradebook.db"
    spec = (NB, [("a", 2, ["f"])], [("w", 2, "markdown")])
    gradebook.sync_gradebook(db, "lab", {"s1": _result("s1", {"f": 2.0})}, spec)
    grades, comments, score, _ = _scores(db, "s1")
    assert grades["w"] == (0.0, None, False) and comments["w"] == "No response." and score == 2.0
    with Gradebook(f"sqlite:///{db}") as gb:
        gb.find_grade("a", NB, "lab", "s1").manual_score = 0.5
        gb.db.commit()
    writer = gradebook.GradebookWriter(db, "lab", spec)
    try:
        writer.write([_result("s1", {"f": 1.0})], fresh=False)  # carried over: the mark is kept, not flagged
        assert _scores(db, "s1")[0]["a"] == (1.0, 0.5, False)
        writer.write([_result("s1", {"f": 2.0})])  # graded again: kept and flagged
    finally:
        writer.close()
    grades, _, score, _ = _scores(db, "s1")
    assert grades["a"] == (2.0, 0.5, True) and score == 0.5


def test_the_late_penalty_is_taken_from_the_scores_just_written(tmp_path):
    db = tmp_path / "gradebook.db"
    spec = (NB, [("a", 2, ["f"]), ("b", 3, ["g"])], [])
    with Gradebook(f"sqlite:///{db}") as gb:
        gb.update_or_create_assignment("lab", duedate="2026-01-01 12:00:00 UTC")
    config = Config()
    config.LateSubmissionPlugin.penalty_method = "zero"
    late = gradebook.late_plugin(config)
    for points in ({"f": 2.0}, {"f": 2.0, "g": 3.0}):  # first 2 points, then 5: the penalty follows
        gradebook.sync_gradebook(db, "lab", {"s1": _result("s1", points, timestamp="2026-01-02 12:00:00 UTC")},
                                 spec, late=late)
        assert _scores(db, "s1")[2:] == (sum(points.values()), sum(points.values()))
    gradebook.sync_gradebook(db, "lab", {"s1": _result("s1", {"f": 1.0}, timestamp="2026-01-01 11:00:00 UTC")},
                             spec, late=late)
    assert _scores(db, "s1")[2:] == (1.0, None)


def test_a_new_submission_gets_the_rows_nbgrader_gives_one(tmp_path):
    """The writer makes a submission's rows itself (one commit a batch): the same rows as nbgrader's
    ``add_submission``, task cells included (a course's gradebook may have them)."""
    db = tmp_path / "gradebook.db"
    spec = (NB, [("a", 2, ["f"])], [("w", 1, "markdown")])
    with Gradebook(f"sqlite:///{db}") as gb:
        gb.update_or_create_assignment("lab")
        gb.update_or_create_notebook(NB, "lab")
        gb.update_or_create_task_cell("t", NB, "lab", max_score=1.0, cell_type="markdown")
    gradebook.sync_gradebook(db, "lab", {"ours": _result("ours", {"f": 2.0})}, spec)
    with Gradebook(f"sqlite:///{db}") as gb:
        gb.add_student("theirs")
        gb.add_submission("lab", "theirs")

        def rows(sid):
            nb = gb.find_submission_notebook(NB, "lab", sid)
            return (sorted((g.name, type(g.cell).__name__) for g in nb.grades),
                    sorted((c.name, type(c.cell).__name__) for c in nb.comments))

        assert rows("ours") == rows("theirs")
        assert ("t", "TaskCell") in rows("ours")[0] and ("w", "SolutionCell") in rows("ours")[1]
        assert gb.find_submission("lab", "ours").score == 2.0


def test_the_schema_version_read_off_nbgrader_s_migrations_is_alembic_s_head_and_the_kit_s(tmp_path):
    import os

    import nbgrader
    from alembic.config import Config
    from alembic.script import ScriptDirectory

    scripts = os.path.join(os.path.dirname(nbgrader.__file__), "alembic")
    cfg = Config()
    cfg.set_main_option("script_location", scripts)
    assert nbgrader_db._head_of_migrations(os.path.join(scripts, "versions")) == \
        ScriptDirectory.from_config(cfg).get_current_head() == nbgrader_db.installed_revision() \
        == nbgrader_db.SCHEMA_REVISION
    # what this reading does not understand goes to alembic: two heads, an annotated script
    (tmp_path / "a.py").write_text("revision = 'aa'\ndown_revision = None\n")
    (tmp_path / "b.py").write_text("revision = 'bb'\ndown_revision = 'aa'\n")
    assert nbgrader_db._head_of_migrations(tmp_path) == "bb"
    (tmp_path / "c.py").write_text("revision = 'cc'\ndown_revision = 'aa'\n")
    assert nbgrader_db._head_of_migrations(tmp_path) is None
    (tmp_path / "c.py").write_text("revision: str = 'cc'\ndown_revision: str = 'bb'\n")
    assert nbgrader_db._head_of_migrations(tmp_path) is None
