"""Tests of autograder.notebook (check table, grade for nbgrader) and the in-process runner."""
import json

import nbformat
import numpy as np
import pytest

from autograder import notebook, runner

SOLUTION = "solutions/toylab/toylab.ipynb"


def test_solution_scores_full_marks_in_process(toy_root):
    res = runner.grade_notebook(toy_root / SOLUTION, "toylab", student_id="ana")
    assert res["score"] == res["max_score"] == 6.0
    assert res["status"] == "graded" and not res["cell_errors"]


def test_mutant_cell_loses_points(toy_root):
    mutant = (toy_root / "autograder/mutants/toylab/negated_roots.py").read_text()
    res = runner.grade_notebook(toy_root / SOLUTION, "toylab", extra_cells=[mutant])
    failed = {c["name"] for c in res["checks"] if not c["passed"]}
    assert failed == {"test_poles_second_order", "test_poles_third_order"}
    assert res["score"] == 3.0


def test_check_prints_table_and_not_yet_done(toy_root, capsys):
    ns = {"LAB": "toylab", "np": np}
    exec("def dc_gain(num, den):\n    raise NotImplementedError('write me')\n"
         "def poles(den):\n    return np.roots(den) + 1\n", ns)
    exec("from autograder.notebook import check\ncheck()", ns)
    out = capsys.readouterr().out
    assert "not yet done" in out and "FAILED" in out and "public checks: 0/2 points" in out
    assert "test_dc_gain_second_order" not in out  # hidden checks never run in check()
    exec("check('dc_gain')", ns)
    out = capsys.readouterr().out
    assert "poles" not in out.split("public checks")[0].split("\n", 2)[2]


def test_grade_returns_points_says_why_and_writes_no_stderr(toy_root, capfd):
    ns = {"LAB": "toylab", "np": np}
    exec("import sys, warnings\n"
         "def dc_gain(num, den):\n    print('noise', file=sys.stderr); warnings.warn('w')\n"
         "    return num[-1] / den[-1]\n"
         "def poles(den):\n    return [0.0]\n", ns)
    exec("from autograder.notebook import grade\n"
         "out = (grade('dc_gain'), grade('dc_gain', hidden=True), grade('poles'), grade('poles', hidden=True))", ns)
    assert ns["out"] == (1.0, 2.0, 0.0, 0.0)
    captured = capfd.readouterr()
    # the student's own noise is silenced; each failing public check gets one line (hidden ones none)
    assert captured.err == "" and "noise" not in captured.out
    lines = captured.out.splitlines()
    assert len(lines) == 1 and lines[0].startswith("test_poles_second_order: Called poles(") and "shape" in lines[0]


def test_grade_finds_lab_from_function_name(toy_root):
    ns = {}
    exec("def dc_gain(num, den):\n    return num[-1] / den[-1]\n", ns)
    exec("from autograder.notebook import grade\np = grade('dc_gain')", ns)
    assert ns["p"] == 1.0


def test_runner_skips_test_cells_strips_magics_and_survives_failing_cells():
    nb = nbformat.v4.new_notebook()
    nb.cells = [
        nbformat.v4.new_code_cell("%matplotlib inline\nimport numpy as np\n!ls /"),
        nbformat.v4.new_code_cell("1/0"),
        nbformat.v4.new_code_cell("x = 41\ndisplay(x)\nget_ipython().run_line_magic('time', '')"),
        nbformat.v4.new_code_cell("x = 0", metadata={"nbgrader": {"grade": True, "solution": False}}),
        nbformat.v4.new_code_cell("%%bash\nrm -rf /"),
        nbformat.v4.new_code_cell("x += 1\nimport sys\nsys.exit(3)"),
        nbformat.v4.new_code_cell("def f(:"),
    ]
    ns, errors = runner.execute_notebook(nb)
    assert ns["x"] == 42
    assert [e["cell"] for e in errors] == [1, 5, 6]
    assert "ZeroDivisionError" in errors[0]["error"] and "sys.exit(3)" in errors[1]["error"]
    assert "SyntaxError" in errors[2]["error"]


@pytest.mark.parametrize("data, needle", [(b"", "empty"), (b"\x89PNG\x00\xff", "not text"), (b'{"cells": [', "not valid JSON"),
                                          (b"[1, 2]", "not a Jupyter notebook"),
                                          (json.dumps({"nbformat": 4, "nbformat_minor": 5, "metadata": {}, "cells": []}).encode(), "no code cells")])
def test_read_notebook_explains_bad_files(data, needle):
    with pytest.raises(runner.NotebookError, match=needle):
        runner.read_notebook(data)


def test_call_function_kinds():
    ns = {}
    exec("import time\n"
         "def slow():\n    while True: pass\n"
         "def stub():\n    raise NotImplementedError('todo')\n"
         "def boom(x):\n    return 1 / x\n"
         "def weird():\n    return object()\n"
         "def mutate(a):\n    a.append(9); return len(a)\n", ns)
    ns["value"] = 3
    assert runner.call_function(ns, "nope", (), {})[0] == "missing"
    assert runner.call_function(ns, "value", (), {})[0] == "missing"
    assert runner.call_function(ns, "stub", (), {})[0] == "not yet done"
    kind, detail = runner.call_function(ns, "boom", (0,), {})
    assert kind == "exception" and "ZeroDivisionError" in detail
    assert runner.call_function(ns, "weird", (), {})[0] == "wrong type"
    assert runner.call_function(ns, "slow", (), {}, timeout=0.2)[0] == "timeout"
    args = [[1, 2]]
    kind, detail = runner.call_function(ns, "mutate", args, {})
    assert kind == "changed its input" and "argument a in place" in detail  # issue 14: reported, not hidden
    assert args == [[1, 2]]  # the grader's inputs are copied before the student sees them


def test_check_module_runs_as_a_pytest_suite(toy_root):
    import subprocess
    import sys

    def run(notebook):
        proc = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "-p", "autograder.pytest_plugin",
                               str(toy_root / "autograder/checks/toylab.py"), "--notebook", str(toy_root / notebook)],
                              capture_output=True, text=True, cwd=toy_root)
        return proc.stdout.strip().splitlines()[-1]

    assert "4 passed" in run(SOLUTION)
    assert "4 failed" in run("labs/toylab/toylab.ipynb")
