"""Tests of what course grade writes for people: feedback pages and autograded notebooks (no hidden inputs,
titles a student understands), the item analysis, the LMS sheet, and file permissions."""
import csv
import os
import stat

import nbformat

from autograder import batch, gradebook, lms, outputs, report
from course import nbcells
from autograder.runner import Node

HIDDEN_INPUT = "den=[1.0, 7.3125, 12.5]"
RESULT = {
    "student_id": "ana", "lab": "toylab", "score": 1.0, "max_score": 3.0, "status": "graded", "message": "1/3 points",
    "manual_max_score": 2.0,
    "checks": [
        {"name": "test_poles_second_order", "functions": ["poles"], "hidden": False, "points": 1.0,
         "max_points": 1.0, "passed": True, "status": "passed", "message": ""},
        {"name": "test_poles_third_order", "functions": ["poles"], "hidden": True, "points": 0.0, "max_points": 2.0,
         "passed": False, "status": "failed", "message": f"poles({HIDDEN_INPUT}) gave [1, 2], expected [-1.5, -4]"},
    ],
    "cell_errors": [],
}
SUBMITTED = Node.wrap({"cells": [
    {"cell_type": "markdown", "metadata": {}, "source": "# Toy"},
    {"cell_type": "code", "metadata": {"nbgrader": {"grade": False, "solution": True, "grade_id": "poles"}},
     "source": "def poles(den):\n    return [1, 2]\n", "outputs": [], "execution_count": 3},
    {"cell_type": "code", "metadata": {"nbgrader": {"grade": True, "solution": False, "grade_id": "test_poles",
                                                    "points": 3}},
     "source": "points = 3  # the student edited the test cell", "outputs": [], "execution_count": None},
    {"cell_type": "markdown", "metadata": {"nbgrader": {"grade": True, "solution": True, "grade_id": "written_x",
                                                        "points": 2}},
     "source": "Question?\n\nBecause the pole is slow."},
]})
RELEASED = Node.wrap({"cells": [
    dict(SUBMITTED["cells"][0]),
    {"cell_type": "code", "metadata": {"nbgrader": {"grade": True, "solution": False, "grade_id": "test_poles",
                                                    "points": 3, "locked": True}},
     "source": 'points = grade("poles")\npoints', "outputs": [], "execution_count": None},
], "metadata": {}})
CELLS = [("test_poles", 3.0, ["poles"])]


def test_feedback_page_hides_hidden_inputs_and_points_to_the_students_code():
    page = outputs.render_feedback(RESULT, SUBMITTED)
    assert "7.3125" not in page and "-1.5" not in page
    assert "wrong result on inputs you do not see" in page
    assert "poles(): your inputs (second order)" in page and "test_poles_third_order" not in page
    assert "poles() is defined in code cell 1" in page and "return [1, 2]" not in page
    assert "2 more points" in page  # the written answer is graded by hand


def test_autograded_notebook_restores_test_cells_and_shows_check_messages():
    nb = nbformat.reads(outputs.autograded_notebook(SUBMITTED, RELEASED, RESULT, CELLS), as_version=4)
    nbformat.validate(nb)
    test = [c for c in nb.cells if nbcells.grade_id(c) == "test_poles"][0]
    assert test.source.startswith('points = grade("poles")')  # the student's edit is undone
    text = test.outputs[0]["text"]
    assert "[passed] poles(): your inputs" in text and "[FAILED] poles(): hidden inputs" in text
    assert "7.3125" not in text
    assert test.outputs[1]["data"]["text/plain"] == "1"
    assert outputs.written_answers(SUBMITTED) == {"written_x": "Question?\n\nBecause the pole is slow."}


def test_item_analysis_groups_messages_across_students(tmp_path):
    def rec(sid, value):
        ok = value == 2
        return {"student_id": sid, "score": 1.0 if ok else 0.0, "max_score": 1.0, "checks": [
            {"name": "test_f", "functions": ["f"], "hidden": False, "max_points": 1.0, "passed": ok,
             "status": "passed" if ok else "failed", "message": "" if ok else f"f({value}) gave {value + 1}"}]}

    results = {"a": rec("a", 2), "b": rec("b", 3), "c": rec("c", 5), "d": rec("d", 7)}
    rows = report.item_analysis(results)
    assert rows[0]["failed"] == 3 and rows[0]["common_message"] == "f(#) gave #" and rows[0]["common_count"] == 3
    report.write_report(tmp_path, "toylab", results)
    assert (tmp_path / "scores.png").read_bytes()[:4] == b"\x89PNG"
    assert "3/4" in (tmp_path / "report.md").read_text()
    assert list(csv.DictReader(open(tmp_path / "items.csv")))[0]["failed"] == "3"


def test_gradebook_manual_cell_and_lms_sheet(tmp_path):
    spec = ("toylab", CELLS, [("written_x", 2.0, "markdown")])
    rec = dict(RESULT, answers={"written_x": "Because the pole is slow."})
    empty = dict(RESULT, student_id="ben", answers={"written_x": "YOUR ANSWER HERE"})
    gradebook.sync_gradebook(tmp_path / "gradebook.db", "toylab", {"ana": rec, "ben": empty}, spec)
    from nbgrader.api import Gradebook

    with Gradebook(f"sqlite:///{tmp_path / 'gradebook.db'}") as gb:
        ana = gb.find_grade("written_x", "toylab", "toylab", "ana")
        ben = gb.find_grade("written_x", "toylab", "toylab", "ben")
        assert ana.needs_manual_grade and ana.auto_score is None and ana.max_score == 2.0
        assert not ben.needs_manual_grade and ben.auto_score == 0.0
        assert gb.find_comment("written_x", "toylab", "toylab", "ben").auto_comment == "No response."
        assert gb.find_submission("toylab", "ana").max_score == 5.0
    sheet = lms.write_lms_csv(tmp_path / "gradebook.db", tmp_path / "lms.csv").read_text().splitlines()
    assert sheet[0] == "Student,ID,SIS User ID,SIS Login ID,Section,toylab,Total"
    assert sheet[1] == "Points Possible,,,,,5,5" and sheet[2] == "ana,,,ana,,1,1"


def test_outputs_are_readable_by_the_group(tmp_path):
    mask = os.umask(0o022)
    os.umask(mask)
    batch.write_atomic(tmp_path / "grades.csv", b"x\n")
    mode = stat.S_IMODE((tmp_path / "grades.csv").stat().st_mode)
    assert mode == 0o666 & ~batch._UMASK
    if batch._UMASK == 0o022:
        assert mode == 0o644
