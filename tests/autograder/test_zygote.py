"""autograder.sandbox.zygote: which warm-ups a lab's zygote runs."""
from pathlib import Path

from autograder.sandbox import zygote

ROOT = Path(__file__).resolve().parents[2]


def test_the_sympy_warm_up_runs_for_the_labs_whose_text_uses_sympy(tmp_path):
    assert zygote._lab_mentions(ROOT / "labs" / "lab2", "sympy")
    assert not zygote._lab_mentions(ROOT / "labs" / "lab1", "sympy")
    # no lab folder given: everything is warmed; a folder without notebooks mentions nothing
    assert zygote._lab_mentions(None, "sympy") and zygote._lab_mentions(tmp_path / "missing", "sympy") is False
    (tmp_path / "x.ipynb").write_text('{"cells": [{"source": "import sympy"}]}')
    assert zygote._lab_mentions(tmp_path, "sympy")
