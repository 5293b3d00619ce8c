"""Tests of autograder/checks/lab6.py: float32-level matrices pass, an evenly-spaced-only response fails."""
import numpy as np
import scipy.linalg

from autograder import framework, runner
from autograder.checks import lab6
from course.models.flexible_joint import FlexibleJoint


def _plant(params):
    return FlexibleJoint(**{k: params[k] for k in lab6._KEYS})


def matrices(params):
    plant = _plant(params)
    return plant.A, plant.B


def response(params, K, q_des, t):
    out = _plant(params).setpoint_response(K, q_des, t)
    return out.x, out.u                      # what the student's function returns: the pair (x, u)


def run(check, ns, student_id="ana"):
    return framework.run_check(check, runner.NamespaceStudent(ns), lab="lab6", student_id=student_id)


def test_float32_matrices_keep_their_points():
    f32 = lambda params: tuple(np.asarray(M, dtype=np.float32) for M in matrices(params))
    result = run(lab6.test_matrices_hidden, {"flexible_joint_matrices": f32})
    assert result["passed"], result["message"]


def test_matrices_with_swapped_dampings_fail_on_the_undamped_link():
    def swapped(params):
        return matrices({**params, "d_q": params["d_theta"], "d_theta": params["d_q"]})
    assert not run(lab6.test_matrices_hidden, {"flexible_joint_matrices": swapped})["passed"]


def test_response_that_assumes_even_spacing_fails():
    def even_only(params, K, q_des, t):
        t = np.asarray(t, dtype=float)
        A_cl = _plant(params).closed_loop_A(K)
        step = scipy.linalg.expm(A_cl * (t[1] - t[0]))
        x_des = np.array([q_des, 0.0, q_des, 0.0])
        e = [-x_des]
        for _ in t[1:]:
            e.append(step @ e[-1])
        e = np.array(e)
        return e + x_des, -e @ np.asarray(K, dtype=float)
    public = run(lab6.test_response_public, {"setpoint_response": even_only})
    assert public["passed"], public["message"]
    hidden = run(lab6.test_response_hidden, {"setpoint_response": even_only})
    assert not hidden["passed"] and "unevenly spaced" in hidden["message"]
    right = run(lab6.test_response_hidden, {"setpoint_response": response})
    assert right["passed"], right["message"]
