"""A released lab's test cells grade correctly under plain ``nbgrader autograde`` too, and agree with course grade."""
import importlib.util
from pathlib import Path

import pytest

from autograder import synth

ROOT = Path(__file__).resolve().parent.parent.parent
TOY = Path(__file__).parent / "fixtures" / "toycourse"


def _bench():
    spec = importlib.util.spec_from_file_location("grading_benchmark", ROOT / "benchmarks" / "grading.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.mark.slow
def test_nbgrader_autograde_agrees_with_course_grade(tmp_path):
    bench = _bench()
    subs = [s for s in synth.standard_variants(TOY, "toylab", 4)]
    theirs, _ = bench.run_nbgrader(TOY, "toylab", "toylab.ipynb", subs, tmp_path)
    ours, _, _, memory = bench.run_course_grade(TOY, "toylab", "toylab.ipynb", subs, tmp_path, 2, None, "t")
    assert theirs == ours
    assert sorted(ours.values()) == [3.0, 3.0, 3.0, 6.0]  # broken, partial, wrong (a mutant), correct
    assert memory.peak_mb > 0  # the grader process at least was measured
