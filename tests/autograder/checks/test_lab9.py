"""Lab 9's checks: the reference passes for many ids, the inputs hold the promised edge cases, and the simulated
check fails a PID without anti-windup on its own (not only through the sample-by-sample comparison)."""
import math

import numpy as np
import pytest

from autograder.checks import lab9
from autograder.framework import CheckFailed, check_rng, checks_of, run_check
from course.models import pid as ref
from course.seeding import student_rng


class _Student:
    """A student whose pid_step is ``step`` and whose poles are the reference model's."""

    def __init__(self, step=ref.pid_step):
        self.step = step

    def call(self, name, *args):
        if name == "pid_step":
            return self.step(*args)
        if name == "closed_loop_poles":
            arm, r, gains = args
            return ref.closed_loop_poles(ref.PendulumArm(**arm), r, ref.PIDGains(**gains))
        raise AssertionError(name)


@pytest.mark.parametrize("student_id", ["s1", "Łukasz", "x" * 30])
def test_reference_passes_every_check(student_id):
    for fn in checks_of(lab9):
        result = run_check(fn, _Student(), lab="lab9", student_id=student_id)
        assert result.passed, (fn.__name__, student_id, result)


@pytest.mark.parametrize("seed", range(20))
def test_inputs_hold_the_edge_cases(seed):
    for negative in (False, True):
        task = lab9.arm_and_task(student_rng("lab9", f"id{seed}", "design"), negative=negative)
        p, arm, r = task["params"], task["arm"], task["r"]
        assert abs(p["Kp"] * r) > 1.5 * p["u_max"]                       # the limit binds hard
        hold = abs(arm["mgl"] * math.sin(r) - task["tau_d"])
        assert hold < p["u_max"] < 1.7 * hold                            # reachable, but not by much
        assert abs(task["tau_d"]) >= 0.24 * arm["mgl"]                    # not a small disturbance
        assert all(abs(p[k] - 1.0) > 1e-3 for k in ("Kp", "Ki", "Kd")) and p["Tf"] > 0
        assert (r < 0) == negative
    cases = lab9._pole_cases(student_rng("lab9", f"id{seed}", "poles"), hidden=True)
    assert any(g["Tf"] == 0.0 for _, _, g in cases)
    assert any(r > math.pi / 2 for _, r, _ in cases) and any(r == 0.0 for _, r, _ in cases)


def _sim_check(step, hidden=False):
    fn = lab9.test_pid_in_simulator_hidden if hidden else lab9.test_pid_in_simulator_public
    return run_check(fn, _Student(step), lab="lab9", student_id="s7")


def test_simulated_check_alone_fails_a_pid_without_anti_windup():
    def no_anti_windup(params, state, r, y):
        return ref.pid_step(dict(params, anti_windup="none"), state, r, y)

    result = _sim_check(no_anti_windup)
    assert not result.passed and "windup" in result.message


def test_simulated_check_alone_fails_a_pi_controller_and_an_unlimited_output():
    def no_integral(params, state, r, y):
        return ref.pid_step(dict(params, Ki=0.0), state, r, y)

    def unlimited(params, state, r, y):
        _, s = ref.pid_step(params, state, r, y)
        return ref.pid_step(dict(params, u_max=math.inf), state, r, y)[0], s

    assert "integral action" in _sim_check(no_integral).message
    assert "beyond the limit" in _sim_check(unlimited).message


def test_wrong_return_shapes_fail_with_a_message():
    result = run_check(lab9.test_pid_step_public, _Student(lambda *a: 1.0), lab="lab9", student_id="s1")
    assert result.status == "failed" and "pair (u, state)" in result.message
    result = run_check(lab9.test_pid_step_public, _Student(lambda *a: ("x", None)), lab="lab9", student_id="s1")
    assert result.status == "failed" and "finite torque" in result.message


def test_sequence_check_names_the_first_wrong_sample():
    def kick(params, state, r, y):                    # derivative of the error: wrong from sample 0
        u, s = ref.pid_step(params, state, r, y)
        return (u + 1e-3 if state is None else u), s

    result = run_check(lab9.test_pid_step_public, _Student(kick), lab="lab9", student_id="s1")
    assert not result.passed and "sample 0" in result.message and "y_prev = y" in result.message
    with pytest.raises(CheckFailed):
        lab9._check_sequence(_Student(kick), dict(lab9.arm_and_task(np.random.default_rng(1))["params"]), 1.0,
                             [0.0, 0.1], "by hand")


@pytest.mark.parametrize("student_id", ["course-check", "wkmqmklst", "24uvfq02m"])
def test_simulated_tasks_saturate_for_ids_whose_first_draw_did_not(student_id):
    # these ids' first draws had Kp r below 1.5 u_max (the output hardly saturated and the anti-windup went
    # untested in one of the simulator checks); arm_and_task draws again
    redrawn = 0
    for name, negative in (("test_pid_in_simulator_public", False), ("test_pid_in_simulator_hidden", True)):
        first = lab9._draw_task(check_rng("lab9", student_id, name), negative)
        task = lab9.arm_and_task(check_rng("lab9", student_id, name), negative=negative)
        p = task["params"]
        assert abs(p["Kp"] * task["r"]) > 1.5 * p["u_max"] and (task["r"] < 0) == negative
        redrawn += first != task
    assert redrawn >= 1


def test_simulated_check_stops_at_the_first_torque_beyond_the_limit():
    calls = []

    def unlimited(params, state, r, y):                # the unlimited v: |u| > u_max from the first call
        calls.append(y)
        _, s = ref.pid_step(params, state, r, y)
        return ref.pid_step(dict(params, u_max=math.inf), state, r, y)[0], s

    for hidden in (False, True):
        calls.clear()
        result = _sim_check(unlimited, hidden=hidden)
        assert not result.passed and "beyond the limit" in result.message
        assert len(calls) == 1


@pytest.mark.parametrize("seed", range(10))
def test_disturbance_phase_is_long_enough_for_the_reference(seed):
    # the phase is short (1.5 s) but not too short: the reference settles well inside SS_TOL, so the error
    # limit is SS_TOL itself, not widened to twice the reference's own error
    for name, negative in (("test_pid_in_simulator_public", False), ("test_pid_in_simulator_hidden", True)):
        task = lab9.arm_and_task(check_rng("lab9", f"id{seed}", name), negative=negative)
        t, theta, _ = lab9.simulate(task, ref.pid_step)
        assert t[-1] == pytest.approx(lab9.PHASE + lab9.DISTURBED - lab9.DT)
        assert abs(task["r"] - theta[-1]) < 0.25 * lab9.SS_TOL
