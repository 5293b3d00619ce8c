"""The reference sweep with a small number of ids: every lab's solution scores full marks for every id.

``benchmarks/reference_sweep.py`` runs the same sweep with 1,000 ids per lab (and the correct
alternatives with ``--alternatives``); here 20 random ids per lab, plus ids that once exposed an
unfair check, keep the suite cheap (the solution is executed once, the checks run in-process).
"""
import importlib.util
from pathlib import Path

import pytest

from autograder import release

ROOT = Path(__file__).resolve().parent.parent.parent

#: ids for which a check once failed the reference (issue 14): lab 4's L = 0 motor with a pole above 1e4 rad/s
REGRESSION_IDS = ["wcxmip58fu", "bz3gyo66u", "xkqlto"]  # xkqlto: lab 9 reference 3 mrad at t = 2 s


def _sweep_module():
    spec = importlib.util.spec_from_file_location("reference_sweep", ROOT / "benchmarks" / "reference_sweep.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_student_ids_are_distinct_and_reproducible():
    sweep = _sweep_module()
    ids = sweep.student_ids(200, seed=3)
    assert len(set(ids)) == 200
    assert ids == sweep.student_ids(200, seed=3)
    assert ids != sweep.student_ids(200, seed=4)


@pytest.mark.parametrize("lab", release.lab_names(ROOT))
def test_solution_full_marks_for_random_ids(lab, monkeypatch):
    monkeypatch.setenv("MPLBACKEND", "Agg")
    sweep = _sweep_module()
    ids = sweep.student_ids(20, seed=2026) + REGRESSION_IDS
    (row,) = sweep.sweep(lab, ids, ROOT)
    assert row["ids"] == len(ids)
    assert not row["failures"], "\n".join(f"{sid}: {check} ({status}): {msg}"
                                          for sid, check, status, msg in row["failures"][:5])


def test_sweep_reports_a_failing_check(tmp_path, monkeypatch):
    # a check that fails for some ids must show up: the sweep is not a test that cannot fail
    monkeypatch.setenv("MPLBACKEND", "Agg")
    sweep = _sweep_module()
    toy = ROOT / "tests" / "autograder" / "fixtures" / "toycourse"
    import shutil

    kit = tmp_path / "kit"
    shutil.copytree(toy, kit)
    checks = kit / "autograder" / "checks" / "toylab.py"
    checks.write_text(checks.read_text() + '''

@check("dc_gain", points=1, hidden=True)
def test_unfair_for_some_ids(student, rng):
    expect_true(rng.uniform() < 0.5, "fails for about half of the ids")
''')
    (row,) = sweep.sweep("toylab", sweep.student_ids(10, seed=1), kit)
    failing = {f[0] for f in row["failures"]}
    assert 0 < len(failing) < 10
    assert all(f[1] == "test_unfair_for_some_ids" for f in row["failures"])
