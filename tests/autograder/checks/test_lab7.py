"""Tests of autograder/checks/lab7.py: correct work keeps its points (issue 14 items 2, 4, 5), wrong work loses them.

The student is a namespace of plain functions (the course's own pieces, or variants of them), so
each test runs single checks in-process in well under a second.
"""
import math

import control
import numpy as np
import pytest

from autograder import framework, runner
from autograder.checks import lab7
from course.models import roger as R
from sim.reach import REFERENCE_PIECES


def reference_namespace(**overrides):
    ns = {
        "pd_torque": REFERENCE_PIECES["pd_torque"],
        "eye_angle_error": R.image_angle_error,
        "triangulate": R.triangulate,
        "choose_arm": R.choose_arm,
        "arm_inverse_kinematics": lambda x, y, elbow: tuple(REFERENCE_PIECES["arm_inverse_kinematics"](x, y, elbow)),
        "second_order_metrics": lambda kp, kd: {
            "zeta": kd / (2 * math.sqrt(kp)), "omega_n": math.sqrt(kp),
            "overshoot": lab7.overshoot_for_damping(kd / (2 * math.sqrt(kp)))},
        "damping_cases": lambda: {"under": (36.0, 4.8), "critical": (36.0, 12.0), "over": (36.0, 19.2)},
        "error_traces": lambda time, reference, actual, t_start, t_contact: dict(
            zip(("time", "error"), lab7._reference_traces(np.asarray(time), np.asarray(reference),
                                                          np.asarray(actual), t_start, t_contact))),
    }
    ns.update(overrides)
    return ns


def run(check, ns, student_id="ana"):
    return framework.run_check(check, runner.NamespaceStudent(ns), lab="lab7", student_id=student_id)


@pytest.mark.parametrize("student_id", [f"id{k}" for k in range(12)])
def test_triangulation_after_foveation_is_fair_for_every_id(student_id):
    # issue 14 item 2: the reference triangulation of the foveated angles passes for every id
    result = run(lab7.test_triangulate_after_foveation_in_simulator, reference_namespace(), student_id)
    assert result["passed"], result["message"]


def test_triangulation_after_foveation_catches_a_wrong_geometry():
    def off_by_3mm(gl, gr):
        x, y = R.triangulate(gl, gr)
        return x + 0.003, y
    result = run(lab7.test_triangulate_after_foveation_in_simulator, reference_namespace(triangulate=off_by_3mm))
    assert not result["passed"]


def test_foveated_angles_are_near_the_true_bearings():
    ball = (0.8, 0.3)
    gl, gr = lab7.foveated_eye_angles(ball)
    assert abs(gl - math.atan2(ball[1] - R.BASELINE, ball[0])) < 0.02
    assert abs(gr - math.atan2(ball[1] + R.BASELINE, ball[0])) < 0.02


def test_damping_ratio_exactly_on_the_boundary_is_allowed():
    # issue 14 item 4: 2 * 0.8 * 6 / (2 * 6) computes to 0.8000000000000002
    assert 2 * 0.8 * 6.0 / (2 * math.sqrt(36.0)) > 0.8
    cases = {"under": (36.0, 2 * 0.8 * 6.0), "critical": (9.0, 6.0), "over": (9.0, 2 * 1.2 * 3.0)}
    result = run(lab7.test_damping_cases_public, reference_namespace(damping_cases=lambda: cases))
    assert result["passed"], result["message"]


def test_damping_ratio_past_the_boundary_is_rejected():
    cases = {"under": (36.0, 2 * 0.801 * 6.0), "critical": (36.0, 12.0), "over": (36.0, 19.2)}
    result = run(lab7.test_damping_cases_public, reference_namespace(damping_cases=lambda: cases))
    assert not result["passed"] and "0.8 itself is allowed" in result["message"]


def float32_pd(kp, kd, ref, q, qd):
    f = lambda v: np.asarray(v, dtype=np.float32)
    return f(kp) * (f(ref) - f(q)) - f(kd) * f(qd)


@pytest.mark.parametrize("check", [lab7.test_pd_torque_public, lab7.test_pd_torque_hidden])
def test_float32_pd_torques_pass(check):
    # issue 14 item 5: a float32 result (right to about 1e-7) keeps its points; the message states the precision
    result = run(check, reference_namespace(pd_torque=float32_pd))
    assert result["passed"], result["message"]


def test_pd_torque_off_by_1e_4_fails_and_says_the_precision():
    wrong = lambda kp, kd, ref, q, qd: 1.0001 * np.asarray(REFERENCE_PIECES["pd_torque"](kp, kd, ref, q, qd))
    result = run(lab7.test_pd_torque_public, reference_namespace(pd_torque=wrong))
    assert not result["passed"] and "float32 precision" in result["message"]


def test_numpy_float32_angle_is_accepted():
    ns = reference_namespace(eye_angle_error=lambda image: None if R.image_angle_error(image) is None
                             else np.float32(R.image_angle_error(image)))
    assert run(lab7.test_eye_angle_error_hidden, ns)["passed"]


def test_error_of_exactly_pi_may_come_out_as_either_end():
    def arctan2_wrap(time, reference, actual, t_start, t_contact):
        time = np.asarray(time)
        keep = (time >= t_start - 1e-12) & (time <= t_contact + 1e-12)
        e = np.asarray(reference)[keep] - np.asarray(actual)[keep]
        return {"time": time[keep] - t_start, "error": np.arctan2(np.sin(e), np.cos(e))}
    rng = np.random.default_rng(3)
    _, reference, actual, _, _ = lab7.trace_log(rng)
    wrapped = np.arctan2(np.sin(reference - actual), np.cos(reference - actual))
    assert np.any(np.isclose(wrapped, np.pi)), "the designed log holds an error of exactly +pi"
    assert run(lab7.test_error_traces_hidden, reference_namespace(error_traces=arctan2_wrap))["passed"]


def test_contact_sample_must_be_kept():
    def exclusive(time, reference, actual, t_start, t_contact):
        time = np.asarray(time)
        keep = (time >= t_start) & (time < t_contact)
        e = (np.asarray(reference)[keep] - np.asarray(actual)[keep] + np.pi) % (2 * np.pi) - np.pi
        return {"time": time[keep] - t_start, "error": e}
    assert not run(lab7.test_error_traces_public, reference_namespace(error_traces=exclusive))["passed"]


@pytest.mark.parametrize("kp, kd", [(36.0, 4.8), (36.0, 12.0), (36.0, 19.2), (9.0, 7.2), (100.0, 1.0)])
def test_closed_form_step_matches_python_control(kp, kd):
    t = np.linspace(0.0, 5.0, 501)
    y = control.step_response(control.tf([kp], [1.0, kd, kp]), timepts=t).outputs
    assert np.allclose(lab7.second_order_step(kp, kd, t), np.ravel(y), atol=1e-6)


@pytest.mark.parametrize("kp, kd", [(9.0, 4.8), (36.0, 12.0), (100.0, 24.0), (9.0, 30.0)])
def test_record_is_long_enough_to_settle(kp, kd):
    t_end = lab7._settled_time(kp, kd)
    m = lab7._theory(kp, kd, t_end, 1e-3)
    assert math.isfinite(m.settling_time) and m.settling_time < 0.9 * t_end


def test_choose_arm_accepts_either_arm_at_y_zero():
    tie_right = lambda x, y: "left" if y > 0 else "right"
    assert run(lab7.test_choose_arm_hidden, reference_namespace(choose_arm=tie_right))["passed"]


@pytest.mark.parametrize("kp, kd, i", [(36.0, 4.8, 2), (9.0, 7.2, 4)])
def test_damping_simulation_is_the_runner_with_the_course_compensator(kp, kd, i):
    # the check's own loop must be the same simulation as sim.run with ComputedTorquePD, bit for bit
    from sim import run as sim_run
    from sim.controllers import ComputedTorquePD
    from sim.roger import RogerScene

    reference = np.array(R.HOME)[i:i + 2] + (0.55, -0.7)
    scene = RogerScene()
    rec = sim_run(scene, ComputedTorquePD(scene.model, (kp, kp), (kd, kd), reference, joints=(i, i + 1), n_dof=6),
                  0.4, control_period=lab7.THEORY_PERIOD)
    time, actual = lab7.computed_torque_step(kp, kd, reference, i, 0.4)
    assert np.array_equal(time, rec.time)
    assert np.array_equal(actual, rec.actual[:, i:i + 2])
