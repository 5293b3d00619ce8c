"""Lab 8's checks: the reference answers pass for many student ids, and the time-domain part can fail on its own."""
import math

import numpy as np
import pytest

from autograder.checks import lab8
from autograder.framework import CheckFailed, checks_of, run_check
from course.models import frequency as fr


class _Reference:
    """A student whose functions are the reference model's (lead_design is the same construction)."""

    def call(self, name, *args):
        if name == "freq_response":
            return fr.evaluate(args[0], args[1], args[2])
        if name == "phase_margin":
            m = fr.loop_margins(*args)
            return m.phase_margin, m.gain_crossover
        if name == "delay_margin":
            return fr.loop_margins(*args).delay_margin
        if name == "lead_compensator":
            num, den, pm, wc, t0 = args
            return tuple(list(x) for x in fr.lead_design(num, den, pm, wc, t0))
        raise AssertionError(name)


@pytest.mark.parametrize("student_id", ["s1", "Łukasz", "x" * 30])
def test_reference_passes_every_check(student_id):
    for fn in checks_of(lab8):
        result = run_check(fn, _Reference(), lab="lab8", student_id=student_id)
        assert result.passed, (fn.__name__, student_id, result)


def _case():
    # the lead needed is about 40 deg, so designs 25 deg below or 20 deg above the target exist; the
    # time-domain part resolves the delay margin to +-30 %: 55/30 > 1/0.7 and 75/55 > 1.3
    return {"num": [4.0], "den": [1.0, 2.0, 0.0], "phase_margin": 55.0, "crossover": 4.0, "delay": 0.05}


@pytest.mark.parametrize("pm_shift, fails", [(0.0, False), (20.0, True), (-25.0, True)])
def test_time_domain_part_catches_a_wrong_margin(pm_shift, fails):
    """A lead designed for another phase margin gets caught by the delayed step responses alone."""
    case = _case()
    pm = case["phase_margin"] + pm_shift
    nc, dc = fr.lead_design(case["num"], case["den"], pm, case["crossover"], case["delay"])
    num_l, den_l = fr.series((nc, dc), (case["num"], case["den"]))
    if fails:
        with pytest.raises(CheckFailed):
            lab8._check_lead_in_time(num_l, den_l, case, "test", dict(case))
    else:
        lab8._check_lead_in_time(num_l, den_l, case, "test", dict(case))


def test_edge_cases_are_what_the_input_design_says():
    rng = np.random.default_rng(0)
    near = fr.loop_margins(*lab8._three_pole(rng, gm=1.03))
    below = fr.loop_margins(*lab8._three_pole(rng, gm=0.96))
    assert 0 < near.phase_margin < 2 and -2 < below.phase_margin < 0
    assert fr.loop_margins(*lab8._arm(rng, w0=400.0)).gain_crossover > 50
    assert fr.loop_margins(*lab8._three_pole(rng, w0=0.004)).gain_crossover < 0.02
    motor = fr.loop_margins(*lab8._motor(rng))
    assert motor.gain_crossover > 30 and math.isfinite(motor.gain_margin)
