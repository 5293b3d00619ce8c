"""Tests of autograder.results: typed records, built in one place, whose crash tracebacks stay with the instructor."""
import json
import pickle

import pytest

from autograder import framework, grading, results, runner
from autograder.results import CheckResult, SubmissionResult


def _make_checks():
    """Two checks, made in a function so that pytest does not collect them as tests of this file."""
    @framework.check("f", points=2)
    def test_crashes(student, rng):
        raise KeyError("a bug in the check")

    @framework.check("f", points=1)
    def test_passes(student, rng):
        pass

    return test_crashes, test_passes


crashing_check, passing_check = _make_checks()


class _Nobody:
    def call(self, name, *args, **kwargs):
        raise AssertionError("not called")


def test_a_crashed_check_keeps_its_traceback_out_of_the_record():
    rec = framework.run_check(crashing_check, _Nobody(), lab="lab0", student_id="ana")
    assert isinstance(rec, CheckResult) and rec.status == "check error" and rec["points"] == 0.0
    assert "KeyError" in rec.traceback and "a bug in the check" in rec.traceback
    # what a student or a results file can see: no traceback anywhere
    assert "traceback" not in rec and "a bug in the check" not in json.dumps(rec)
    assert "a bug in the check" not in rec.message
    assert "a bug in the check" not in json.dumps(rec.to_json())
    assert rec.to_json(instructor=True)["traceback"] == rec.traceback
    # it survives the trips a record makes inside the grader (copies, worker processes)
    assert pickle.loads(pickle.dumps(rec)).traceback == rec.traceback


def test_a_passing_check_has_no_traceback():
    rec = framework.run_check(passing_check, _Nobody(), lab="lab0", student_id="ana")
    assert rec.passed and rec.points == 1.0 and rec.traceback is None
    assert set(rec) == set(CheckResult.FIELDS)


def test_records_round_trip_through_json():
    checks = [framework.run_check(fn, _Nobody(), lab="lab0", student_id="ben") for fn in (crashing_check, passing_check)]
    sub = SubmissionResult.build("lab0", "ben", checks, [{"cell": 3, "error": "NameError: x"}], seconds=0.5)
    back = SubmissionResult.from_json(json.loads(json.dumps(sub.to_json())))
    assert back == sub and isinstance(back.checks[0], CheckResult)
    assert (back.score, back.max_score, back.status) == (1.0, 3.0, "graded")
    assert "1 check error" in back.message and "1 cell(s) raised errors" in back.message
    assert SubmissionResult.from_json(sub.to_json(instructor=True)).checks[0].traceback == checks[0].traceback


@pytest.mark.parametrize("broken", [{}, {"name": "x"}, [], "text"])
def test_from_json_names_what_is_missing(broken):
    with pytest.raises(ValueError, match="CheckResult"):
        CheckResult.from_json(broken)


def test_unusable_notebook_scores_zero_of_the_labs_total():
    rec = SubmissionResult.build("lab0", "cy", [], notebook_error="the file is empty", max_score=7)
    assert (rec.score, rec.max_score, rec.status, rec.message) == (0.0, 7.0, "invalid", "the file is empty")


def test_the_old_names_still_work():
    assert runner.summarise is results.summarise
    assert grading.CheckResult is CheckResult


def test_not_run_matches_a_check_that_ran():
    ran = framework.run_check(passing_check, _Nobody(), lab="lab0", student_id="dee")
    skipped = CheckResult.not_run(passing_check.__check__, "no notebook was submitted")
    assert set(skipped) == set(ran) and skipped.status == "not run" and skipped.points == 0.0


def test_course_check_shows_a_crashed_checks_traceback(tmp_path):
    import shutil

    from autograder import course_check

    from .conftest import TOY

    root = tmp_path / "toy"
    shutil.copytree(TOY, root)
    module = root / "autograder" / "checks" / "toylab.py"
    module.write_text(module.read_text().replace(
        "    expect_close(got, k / a, what=\"DC gain\"",
        "    {}['no such key']\n    expect_close(got, k / a, what=\"DC gain\"", 1))
    report = course_check.check_lab("toylab", root, compare_release=False)
    text = course_check.format_report(report)
    assert not report["ok"] and "test_dc_gain_first_order (check error)" in text
    assert "check test_dc_gain_first_order crashed:" in text and "KeyError: 'no such key'" in text
