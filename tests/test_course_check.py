"""``course check`` on every lab in solutions/ (and on the autograder's toy lab).

Fails when a solution loses points, a released lab errors or earns points, a mutant goes
uncaught, a test cell's points disagree with its checks, or labs/ is stale.
"""
from pathlib import Path

import pytest

from autograder import course_check, release

ROOT = Path(__file__).resolve().parent.parent
TOY = ROOT / "tests" / "autograder" / "fixtures" / "toycourse"

CASES = [pytest.param(ROOT, lab, id=lab) for lab in release.lab_names(ROOT)]
CASES.append(pytest.param(TOY, "toylab", id="toylab-fixture"))


@pytest.mark.parametrize("root, lab", CASES)
def test_course_check(root, lab):
    report = course_check.check_lab(lab, root)
    assert report["ok"], course_check.format_report(report)
    assert report["mutants"], "every lab needs mutants"
