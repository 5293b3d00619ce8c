"""Every statement a lab's figure question makes about the figure holds for every student's inputs.

Lab 3, figure 1: the question under the figure says whether the student's curve first goes down or rises;
checked for 200 random ids against the rightmost root computed by an independent method
(``course.models.latency``, verified by the argument principle) on the figure's own grid.
"""
from course import nbcells
import contextlib
import io

import nbformat
import numpy as np

from course.layout import CourseLayout
from course.models.latency import critical_delay, rightmost_root_real_part
from course.seeding import student_rng

LAYOUT = CourseLayout()
IDS = [f"id-{i}-{int(x)}" for i, x in enumerate(np.random.default_rng(23).integers(0, 10**9, 200))]


def _cells(lab, notebook):
    nb = nbformat.read(LAYOUT.solution_notebook(lab) if notebook == "solution" else LAYOUT.released_notebook(lab),
                       as_version=4)
    inputs = next(c.source for c in nb.cells if nbcells.grade_id(c) == "inputs")
    questions = [c.source for c in nb.cells if "figure-question" in c.metadata.get("tags", [])]
    return inputs, questions, nb


def test_lab3_figure1_question_fits_every_student():
    inputs, questions, nb = _cells("lab3", "released")
    assert _cells("lab3", "solution")[:2] == (inputs, questions)  # the release is current
    assert len(questions) == 1
    assert not any("first go *down*" in c.source for c in nb.cells)  # the old caption, true for about half
    seen = set()
    for sid in IDS:
        ns = {"student_rng": lambda lab, purpose="": student_rng(lab, sid, purpose), "LAB": "lab3"}
        with contextlib.redirect_stdout(io.StringIO()):
            exec(inputs, ns)
        out = io.StringIO()
        with contextlib.redirect_stdout(out):
            exec(questions[0], ns)
        text = out.getvalue()
        a, K = ns["a"], ns["K"]
        t_crit = critical_delay(a, K)[0]
        first = 1.5 * t_crit / 79  # the second delay of the figure's grid, np.linspace(0, 1.5 t_crit, 80)
        down = rightmost_root_real_part(a, K, first) < rightmost_root_real_part(a, K, 0.0)
        says_down, says_up = "first goes DOWN" in text, "rises from the start" in text
        assert says_down != says_up, text
        assert says_down == down, f"{sid}: a = {a}, K = {K}: the question says {text!r}"
        seen.add(down)
    assert seen == {True, False}  # both kinds of loop are drawn, so both branches were checked
