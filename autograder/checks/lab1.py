"""Checks of lab 1, "Closed loop and the direct-drive arm": every expected value comes from course.models.

Input design (per graded function: the regions where the common mistakes show; drawn per student from
the check's ``rng``, plus fixed edge cases every student gets):

* ``closed_loop_tf``: loops with an integrator in G and a sensor gain k_s != 1 (forgetting H, putting it
  in the numerator, positive feedback all change the answer), plus the unity-feedback case; compared at
  s = 0 (DC gain) and at s = j w, with any common factor s^k of the returned numerator and denominator
  cancelled first, so G/(1 + G H) built with python-control's operators (factors uncancelled, as the lab
  asks) is compared by its values, not by its coefficients.
* ``closed_loop_poles``: third-order loops; one hidden loop is drawn so that ordering by magnitude and
  ordering by real part differ (a lightly damped pair and a real pole to its left).
* ``arm_constants``: J far from 1 (forgetting to divide by J, floor division, A J instead of A/J show).
* ``step_metrics``: responses whose final value is NOT 1 (scaled by c in [0.2, 0.6] or [1.5, 4]): a
  student who assumes y_final = 1, or uses an absolute 0.02 band, is caught; under-, near-critically and
  overdamped arms (overshoot 0); the time step is not 1.
* ``classify_damping``: light and heavy damping, exact and rounded zeta = 1, and arms within 1e-5 to 1e-2
  of zeta = 1 on both sides (a loose tolerance such as 1 % is caught).
* ``gain_for_overshoot``: overshoots from 0.5 % to 90 % with J far from 1 (percent vs fraction, log10 vs
  ln, K vs A = K J show), and the simulated overshoot of the student's gain.
"""
import math

import control
import numpy as np

from autograder.framework import check, evaluate_tf, expect_close, expect_equal, expect_siso_tf, fail
from course.models import closed_loop as cl
from course.models.direct_drive import DirectDriveArm
from course.models.direct_drive import step_metrics as reference_step_metrics

LAB = "lab1"

#: What the graded functions may not call (enforced while each one runs, see autograder.rules); the lab
#: text states each rule where its task is set. The loop is to be built from polynomials, the metrics measured.
FORBIDDEN_CALLS = {
    "*": ("course.models", "control.feedback", "control.TransferFunction.feedback", "control.StateSpace.feedback"),
    "step_metrics": ("control.step_info",),
}


# ---------------------------------------------------------------------------------------------
# random inputs
# ---------------------------------------------------------------------------------------------

def _loop(rng):
    """A forward path with an integrator and a lagging sensor H = k_s/(tau s + 1).

    The sensor gain differs from 1 so that forgetting H, or putting it in the numerator, changes
    the answer; every value is rounded to two decimals and kept within a decade or so, so the
    characteristic polynomial is well conditioned and its roots can be compared tightly.
    """
    K = round(float(rng.uniform(1.0, 8.0)), 2)
    z = round(float(rng.uniform(0.5, 4.0)), 2)
    p = round(float(rng.uniform(1.0, 6.0)), 2)
    tau = round(float(rng.uniform(0.05, 0.5)), 2)
    k_s = round(float(rng.uniform(0.5, 2.0)), 2)
    return {"num_G": [K, K * z], "den_G": [1.0, p, 0.0], "num_H": [k_s], "den_H": [tau, 1.0]}


def _arm(rng, zeta=None):
    """An arm (A in N m/rad, J in kg m^2, B in N m s/rad) with J far from 1, so dividing by J matters."""
    J = round(float(10 ** rng.uniform(-2, -0.5)), 4)
    B = round(float(J * rng.uniform(0.5, 4.0)), 5)
    if zeta is None:
        zeta = float(rng.uniform(0.15, 2.5))
    K = (B / J / (2 * zeta)) ** 2
    return {"A": float(K * J), "J": J, "B": B}


# ---------------------------------------------------------------------------------------------
# A. closed-loop transfer function and its poles
# ---------------------------------------------------------------------------------------------

def _check_closed_loop_tf(student, loop):
    got = student.call("closed_loop_tf", loop["num_G"], loop["den_G"], loop["num_H"], loop["den_H"])
    what = "C/R = G/(1 + G H)"
    expect_siso_tf(got, what=what, inputs=loop)
    expected = cl.closed_loop((loop["num_G"], loop["den_G"]), (loop["num_H"], loop["den_H"]))
    w = np.array([0.1, 0.5, 1.0, 2.0, 5.0, 20.0])
    expect_close(evaluate_tf(got, 0.0), float(control.dcgain(expected)), rtol=1e-6,
                 what=f"{what} at s = 0 (the DC gain)", inputs=loop,
                 hint="With an integrator in G, C/R at s = 0 is 1/H(0): a negative value points to positive feedback, "
                      "a value that ignores the sensor gain to H left out of the denominator.")
    expect_close(evaluate_tf(got, 1j * w), expected(1j * w), rtol=1e-6, atol=1e-12,
                 what=f"{what} evaluated at s = j w, w = {w.tolist()} rad/s", inputs=loop,
                 hint="Multiply out: C/R = nG dH / (dG dH + nG nH); the feedback is negative.")


@check("closed_loop_tf", points=2)
def test_closed_loop_tf_public(student, rng):
    _check_closed_loop_tf(student, _loop(rng))


@check("closed_loop_tf", points=2, hidden=True)
def test_closed_loop_tf_hidden(student, rng):
    for _ in range(2):
        _check_closed_loop_tf(student, _loop(rng))
    unity = _loop(rng)
    unity.update(num_H=[1.0], den_H=[1.0])
    _check_closed_loop_tf(student, unity)


def _check_poles(student, loop):
    got = student.call("closed_loop_poles", loop["num_G"], loop["den_G"], loop["num_H"], loop["den_H"])
    expected = cl.closed_loop_poles((loop["num_G"], loop["den_G"]), (loop["num_H"], loop["den_H"]))
    arr = np.atleast_1d(np.asarray(got, dtype=complex)) if isinstance(got, (list, tuple, np.ndarray)) else None
    if arr is None:
        fail(f"expected a 1-D array of (complex) poles, got {type(got).__name__}", what="closed-loop poles",
             inputs=loop)
    expect_close(arr, expected, rtol=1e-6, atol=1e-8, sort="complex", what="closed-loop poles (as a set)",
                 inputs=loop, hint="They are the roots of dG dH + nG nH (not of dG alone).")
    expect_close(arr.real, expected.real, rtol=1e-6, atol=1e-8,
                 what="real parts of the closed-loop poles, in the order returned (rightmost first)", inputs=loop,
                 hint="Sort by decreasing real part, e.g. poles[np.argsort(-poles.real)].")


@check("closed_loop_poles", points=2)
def test_closed_loop_poles_public(student, rng):
    _check_poles(student, _loop(rng))


def _loop_with_crossed_orders(rng, tries=60):
    """A loop whose poles sort differently by magnitude than by real part (about one draw in four)."""
    for _ in range(tries):
        loop = _loop(rng)
        p = cl.closed_loop_poles((loop["num_G"], loop["den_G"]), (loop["num_H"], loop["den_H"]))
        if not np.allclose(p[np.argsort(-p.real)].real, p[np.argsort(np.abs(p))].real):
            return loop
    # a fixed loop with that property: a lightly damped pair right of a real pole of smaller magnitude
    return {"num_G": [4.58, 17.5414], "den_G": [1.0, 1.72, 0.0], "num_H": [0.97], "den_H": [0.48, 1.0]}


@check("closed_loop_poles", points=2, hidden=True)
def test_closed_loop_poles_hidden(student, rng):
    for _ in range(3):
        _check_poles(student, _loop(rng))
    _check_poles(student, _loop_with_crossed_orders(rng))


# ---------------------------------------------------------------------------------------------
# B. the arm's loop constants
# ---------------------------------------------------------------------------------------------

def _check_constants(student, arm):
    got = student.call("arm_constants", arm["A"], arm["J"], arm["B"])
    if not (isinstance(got, (tuple, list)) and len(got) == 2):
        fail(f"expected a pair (K, a), got {type(got).__name__}", what="arm constants", inputs=arm)
    model = DirectDriveArm(**arm)
    expect_close(got[0], model.K, rtol=1e-9, what="K = A/J in 1/s^2 (first element)", inputs=arm)
    expect_close(got[1], model.a, rtol=1e-9, what="a = B/J in 1/s (second element)", inputs=arm)


@check("arm_constants", points=1)
def test_arm_constants_public(student, rng):
    _check_constants(student, _arm(rng))


@check("arm_constants", points=1, hidden=True)
def test_arm_constants_hidden(student, rng):
    for _ in range(3):
        _check_constants(student, _arm(rng))


# ---------------------------------------------------------------------------------------------
# C. step metrics measured on a sampled response
# ---------------------------------------------------------------------------------------------

def _check_metrics(student, arm, scale=1.0, n=4001):
    """Measure the arm's step response scaled by ``scale`` (its final value), as the student must."""
    model = DirectDriveArm(**arm)
    t, y = model.step_response(n=n)
    y = scale * y
    dt = float(t[1] - t[0])
    got = student.call("step_metrics", t, y)
    inputs = {"t": f"{n} samples from 0 to {t[-1]:.4g} s", "y": f"{scale:.4g} x the step response of the arm "
              f"A={arm['A']:.4g}, J={arm['J']:.4g}, B={arm['B']:.4g} (final value {y[-1]:.4g})"}
    if not isinstance(got, dict):
        fail(f"expected a dict with keys 'rise_time', 'overshoot', 'settling_time', got {type(got).__name__}",
             what="step metrics", inputs=inputs)
    missing = {"rise_time", "overshoot", "settling_time"} - set(got)
    if missing:
        fail(f"the dict lacks the key(s) {sorted(missing)}", what="step metrics", inputs=inputs)
    expected = reference_step_metrics(t, y)     # final value = the last sample, as the lab says
    final = "the last sample, y[-1]" if scale == 1.0 else "the last sample y[-1], which is not 1 here"
    # a student may pick the nearest sample instead of interpolating: allow two samples of slack
    expect_close(got["rise_time"], expected.rise_time, rtol=0, atol=2 * dt, what="rise time (10 % to 90 %) in s",
                 inputs=inputs, hint="Rise time runs from the first time y reaches 10 % of the final value to "
                                      f"the first time it reaches 90 %; the final value is {final}.")
    expect_close(got["overshoot"], expected.overshoot, rtol=1e-3, atol=0.05,
                 what="overshoot in percent of the final value", inputs=inputs,
                 hint=f"100 (max y - y_final) / y_final, and 0 when y never exceeds y_final = {final}.")
    expect_close(got["settling_time"], expected.settling_time, rtol=0, atol=2 * dt,
                 what="settling time (2 % band) in s", inputs=inputs,
                 hint="The last time the response is outside 2 % of the final value (a band relative to "
                      f"y_final = {final}), not the first time it enters.")


def _scale(rng, low, high):
    return round(float(rng.uniform(low, high)), 3)


@check("step_metrics", points=2)
def test_step_metrics_public(student, rng):
    _check_metrics(student, _arm(rng, zeta=float(rng.uniform(0.2, 0.6))))
    _check_metrics(student, _arm(rng, zeta=float(rng.uniform(0.3, 0.7))), scale=_scale(rng, 1.5, 4.0))


@check("step_metrics", points=3, hidden=True)
def test_step_metrics_hidden(student, rng):
    _check_metrics(student, _arm(rng, zeta=float(rng.uniform(0.1, 0.3))), scale=_scale(rng, 0.2, 0.6))
    _check_metrics(student, _arm(rng, zeta=float(rng.uniform(0.6, 0.9))))
    _check_metrics(student, _arm(rng, zeta=float(rng.uniform(1.3, 2.5))), scale=_scale(rng, 1.5, 4.0))
    _check_metrics(student, _arm(rng, zeta=float(rng.uniform(0.97, 1.03))), scale=_scale(rng, 0.2, 0.6))


# ---------------------------------------------------------------------------------------------
# D. classify the damping
# ---------------------------------------------------------------------------------------------

def _check_classify(student, arm, label):
    got = student.call("classify_damping", arm["A"], arm["J"], arm["B"])
    model = DirectDriveArm(**arm)
    expect_equal(got, model.classify(), what=f"damping class ({label})", inputs=arm,
                 hint='Return exactly "underdamped", "critically damped" or "overdamped", from zeta = a/(2 sqrt(K)).')


@check("classify_damping", points=2)
def test_classify_public(student, rng):
    _check_classify(student, _arm(rng, zeta=float(rng.uniform(0.2, 0.8))), "a lightly damped arm")
    _check_classify(student, _arm(rng, zeta=float(rng.uniform(1.5, 3.0))), "a heavily damped arm")
    _check_classify(student, _arm(rng, zeta=1.0 + 3e-9), "an arm designed for zeta = 1, which rounding moves slightly")


@check("classify_damping", points=2, hidden=True)
def test_classify_hidden(student, rng):
    # the labels stay neutral: naming the regime would give the expected answer away
    _check_classify(student, _arm(rng, zeta=float(rng.uniform(0.85, 0.95))), "hidden arm 1, near critical damping")
    _check_classify(student, _arm(rng, zeta=float(rng.uniform(1.05, 1.2))), "hidden arm 2, near critical damping")
    _check_classify(student, _arm(rng, zeta=1.0), "hidden arm 3, near critical damping")
    _check_classify(student, _arm(rng, zeta=1.0 + 3e-9), "hidden arm 4, near critical damping")
    # within 1e-5 .. 1e-2 of zeta = 1 on both sides: a loose tolerance (such as 1 %) calls these critical
    for i, side in enumerate((-1.0, 1.0)):
        u = float(10 ** rng.uniform(-5, -2))
        _check_classify(student, _arm(rng, zeta=1.0 + side * u), f"hidden arm {5 + i}, near critical damping")


# ---------------------------------------------------------------------------------------------
# E. gain for a requested overshoot
# ---------------------------------------------------------------------------------------------

def _check_gain(student, J, B, overshoot):
    inputs = {"J": J, "B": B, "overshoot": overshoot}
    got = student.call("gain_for_overshoot", J, B, overshoot)
    expected = DirectDriveArm(A=1.0, J=J, B=B).gain_for_overshoot(overshoot)
    expect_close(got, expected, rtol=1e-6, what="amplifier gain A in N m/rad", inputs=inputs,
                 hint="zeta from the overshoot (percent!), then K = (a / (2 zeta))^2 and A = K J.")
    if not (isinstance(got, (int, float)) and got > 0 and math.isfinite(got)):
        return
    achieved = DirectDriveArm(A=float(got), J=J, B=B).step_metrics(n=8001).overshoot
    expect_close(achieved, overshoot, rtol=2e-3, what="overshoot of the arm simulated with your gain, in %",
                 inputs=inputs)


def _gain_inputs(rng):
    arm = _arm(rng)
    return arm["J"], arm["B"], round(float(rng.uniform(2.0, 40.0)), 1)


@check("gain_for_overshoot", points=2)
def test_gain_public(student, rng):
    _check_gain(student, *_gain_inputs(rng))


@check("gain_for_overshoot", points=2, hidden=True)
def test_gain_hidden(student, rng):
    for _ in range(2):
        _check_gain(student, *_gain_inputs(rng))
    J, B, _ = _gain_inputs(rng)
    _check_gain(student, J, B, round(float(rng.uniform(60.0, 90.0)), 1))   # light damping: zeta < 0.2
    J, B, _ = _gain_inputs(rng)
    _check_gain(student, J, B, round(float(rng.uniform(0.5, 2.0)), 2))     # heavy damping: zeta near 0.8
