"""Tests of course.nbcells: the cell vocabulary agrees with nbgrader's own, and the writers with the readers."""
import itertools

import nbformat
import pytest
from nbgrader import utils as nbgrader_utils

from course import nbcells, notebook_authoring as authoring

FLAGS = list(itertools.product([False, True], repeat=3))


@pytest.mark.parametrize("grade,solution,locked", FLAGS)
def test_readers_agree_with_nbgrader(grade, solution, locked):
    cell = nbformat.v4.new_code_cell("x = 1", metadata={"nbgrader": {"grade": grade, "solution": solution,
                                                                      "locked": locked, "grade_id": "c"}})
    assert nbcells.is_grade(cell) == bool(nbgrader_utils.is_grade(cell))
    assert nbcells.is_solution(cell) == bool(nbgrader_utils.is_solution(cell))
    assert nbcells.is_locked(cell) == bool(nbgrader_utils.is_locked(cell))
    assert nbcells.is_test(cell) == (bool(nbgrader_utils.is_grade(cell)) and not nbgrader_utils.is_solution(cell))


@pytest.mark.parametrize("metadata", [{}, {"nbgrader": None}, {"nbgrader": "x"}, {"nbgrader": []}, None])
def test_odd_metadata_means_no_role(metadata):
    cell = {"cell_type": "code", "source": "", "metadata": metadata}
    assert not (nbcells.is_grade(cell) or nbcells.is_solution(cell) or nbcells.is_test(cell)
                or nbcells.is_locked(cell))
    assert nbcells.grade_id(cell) is None and nbcells.points(cell) == 0.0


def test_writers_give_the_roles_the_readers_see():
    sol = authoring.solution("def f():\n    ### BEGIN SOLUTION\n    return 1\n    ### END SOLUTION", "f")
    test = authoring.tests("grade('f')\ngrade('g')", "test_f", 3)
    md = authoring.markdown("# Lab", grade_id="intro")
    setup = authoring.locked_code("import numpy as np", "setup")
    assert nbgrader_utils.is_locked(setup) and nbcells.is_locked(setup) and not nbcells.is_grade(setup)
    assert nbcells.is_solution(sol) and not nbcells.is_test(sol) and not nbcells.is_locked(sol)
    assert nbcells.is_test(test) and nbcells.is_locked(test) and nbcells.points(test) == 3.0
    assert nbcells.is_locked(md) and not nbcells.is_grade(md)
    nb = nbformat.v4.new_notebook(cells=[md, sol, test])
    assert nbcells.solution_sources(nb) == {"f": "def f():\n    return 1"}
    assert nbcells.graded_cells(nb) == [("test_f", 3.0, ["f", "g"])]


def test_points_that_are_not_numbers_fail_loudly():
    cell = {"cell_type": "code", "metadata": {"nbgrader": {"grade": True, "points": "three", "grade_id": "t"}}}
    with pytest.raises(ValueError, match="points must be a number"):
        nbcells.points(cell)


def test_no_module_rederives_the_test_cell_rule():
    """Cell metadata is read in course.nbcells only (so "grade and not solution" is written once)."""
    import re
    from pathlib import Path

    from course.layout import KIT_ROOT

    reads = re.compile(r"""get\(\s*["']nbgrader["']|\[["']nbgrader["']\]\.get\(""")
    offenders = []
    for folder in ("course", "autograder", "sim", "coursekit", "tests", "benchmarks"):
        for path in (KIT_ROOT / folder).rglob("*.py"):
            if path.name in ("nbcells.py", Path(__file__).name):
                continue
            if reads.search(path.read_text(encoding="utf-8")):
                offenders.append(str(path.relative_to(KIT_ROOT)))
    assert not offenders, offenders
