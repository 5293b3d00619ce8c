"""Tests of course release (nbgrader generate_assignment, public checks) and course check's verdicts."""
import shutil
from pathlib import Path

import nbformat
import pytest

from autograder import course_check, release

HERE = Path(__file__).parent
TOY = HERE / "fixtures" / "toycourse"


@pytest.fixture
def toy_copy(tmp_path):
    root = tmp_path / "course"
    shutil.copytree(TOY, root)
    return root


def test_release_is_deterministic_and_clears_solutions(toy_copy, tmp_path):
    first = release.generate_lab("toylab", toy_copy)
    (toy_copy / "labs").rename(tmp_path / "old-labs")
    release.release(toy_copy, ["toylab"], dist=tmp_path / "dist", log=lambda *a: None)
    written = (toy_copy / "labs" / "toylab" / "toylab.ipynb").read_bytes()
    assert written == first["toylab.ipynb"] == (TOY / "labs" / "toylab" / "toylab.ipynb").read_bytes()
    nb = nbformat.reads(written.decode(), as_version=4)
    text = "\n".join(c.source for c in nb.cells)
    assert "np.roots(den)" not in text and "BEGIN" not in text and "hidden=True" not in text
    assert 'raise NotImplementedError("not yet done' in text and "# Hint: numpy has a function" in text
    public = (tmp_path / "dist" / "autograder" / "checks" / "toylab.py").read_text()
    assert "test_poles_second_order" in public and "test_poles_third_order" not in public
    assert not (tmp_path / "dist" / "solutions").exists()


def test_public_checks_source_refuses_non_literal_hidden():
    src = "from autograder.framework import check\nH = True\n@check('f', points=1, hidden=H)\ndef test_x(student, rng): pass\n"
    with pytest.raises(release.ReleaseError):
        release.public_checks_source(src)


def test_course_check_reports_uncaught_mutant_and_stale_release(toy_copy):
    mdir = toy_copy / "autograder" / "mutants" / "toylab"
    (mdir / "harmless.py").write_text('"""Mutant: identical to the solution."""\nMUTATES = "dc_gain"\n\n\n'
                                      "def dc_gain(num, den):\n    return float(num[-1]) / float(den[-1])\n")
    nb_path = toy_copy / "labs" / "toylab" / "toylab.ipynb"
    nb_path.write_bytes(nb_path.read_bytes().replace(b"Toy lab", b"Toy lab (edited)"))
    report = course_check.check_lab("toylab", toy_copy)
    assert not report["ok"]
    text = "\n".join(report["violations"])
    assert "harmless" in text and "not caught" in text
    assert "differs from what `course release toylab` generates" in text
    caught = {m["name"]: m["caught_by"] for m in report["mutants"]}
    assert caught["negated_roots"] == ["test_poles_second_order", "test_poles_third_order"]


def test_course_check_reports_points_mismatch_and_failing_solution(toy_copy):
    checks = toy_copy / "autograder" / "checks" / "toylab.py"
    checks.write_text(checks.read_text().replace('@check("poles", points=1)', '@check("poles", points=4)')
                      .replace("k / a,", "k / a + 1,"))
    report = course_check.check_lab("toylab", toy_copy, compare_release=False)
    text = "\n".join(report["violations"])
    assert "test cell test_poles is worth 3 points but the checks of poles add up to 6" in text
    assert "solution fails test_dc_gain_first_order" in text
