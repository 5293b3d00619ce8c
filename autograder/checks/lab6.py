"""Checks of lab 6, "Flexible joint": every expected value comes from course.models.flexible_joint.

The student's functions take the plant as a dict ``params`` with keys ``m, b, k, d_q, d_theta``
(SI units) and use the convention ``u = -K x`` with ``x = [q, q', theta, theta']``.

Precision
---------
A and B are compared to 1e-7 relative (float32 arithmetic passes); poles to 1e-6 relative (1e-4 for
placed poles, whose sensitivity to the gains is large); gains to 1e-5 relative (the finger's gains
come from an ill-conditioned system); responses to 1 % of each signal's range (an ODE solver at its
default tolerances passes). Every listed mistake changes a result by far more.

Input design (per graded function: what every student gets, and what is drawn per student)
-------------------------------------------------------------------------------------------
``flexible_joint_matrices``
    Drawn: joints whose numbers are of similar size (every term of A matters), and the finger of
    Table 12.1 with drawn stiffness and dampings (m and b 5000 apart). Fixed: an undamped link with a
    damped motor (d_q = 0, catches swapped dampings and a damping on the wrong row) and m > b (a
    heavy link: catches a division by the wrong inertia that m << b would hide).
``placement_gains``
    Drawn: similar-size joints with slow targets, the finger with fast targets; the two oscillators
    always differ in frequency and damping ratio (catches xi1/xi2 swapped or shared). Fixed: a target
    whose first oscillator is the slower one (omega1 < omega2). No repeated target poles: the lab
    suggests control.place for comparison, which rejects repeated poles for a single input.
``closed_loop_poles``
    Drawn: gains of any sign (stable or not), LQR gains. Fixed: K = 0 (the open loop, a pole at
    exactly 0) and gains on the motor states only.
``perturbed_poles``
    Drawn: +-5 to 30 % stiffness errors. Fixed: k_real = 2 k (far from the model) and k_real = k.
``lqr_gains``
    Drawn: diagonal Q over three decades, R over three decades; the finger with the thesis's Q.
    Fixed: a Q with off-diagonal coupling (catches a Q rebuilt from its diagonal), R = 1e-4 and 1e2.
``setpoint_response``
    Drawn: positive and negative set points, evenly spaced times, LQR gains of drawn costs. Fixed: an
    unevenly spaced time grid (catches a step taken from t[1] - t[0]).
``worst_real_parts``
    Drawn: sorted stiffness lists around the model's. Fixed: a single stiffness.
"""
import numpy as np

from autograder.framework import check, expect_close, expect_true, fail
from course.models.flexible_joint import (
    TABLE_12_1, TABLE_13_1_Q, TABLE_13_1_R, FlexibleJoint, two_oscillator_poles,
)

LAB = "lab6"

#: What the graded functions may not call (enforced while each one runs, see autograder.rules); the lab
#: text states each rule where its task is set. Placement is by coefficient matching; lqr_gains may use control.lqr.
FORBIDDEN_CALLS = {
    "*": ("course.models",),
    "placement_gains": ("control.place", "control.acker", "control.lqr", "scipy.signal.place_poles"),
}

_KEYS = ("m", "b", "k", "d_q", "d_theta")


# ---------------------------------------------------------------------------------------------
# random inputs
# ---------------------------------------------------------------------------------------------

def _moderate_params(rng):
    """A joint with numbers of similar size, so every term of A matters (and every slip shows)."""
    return {"m": float(rng.uniform(0.2, 1.0)), "b": float(rng.uniform(0.05, 0.5)),
            "k": float(rng.uniform(10.0, 60.0)), "d_q": float(rng.uniform(0.05, 0.5)),
            "d_theta": float(rng.uniform(0.05, 0.5))}


def _finger_params(rng):
    """Table 12.1 with the stiffness and dampings drawn around the thesis's values."""
    return {**TABLE_12_1, "k": float(rng.uniform(0.45, 1.1)),
            "d_q": float(TABLE_12_1["d_q"] * rng.uniform(0.6, 1.5)),
            "d_theta": float(TABLE_12_1["d_theta"] * rng.uniform(0.6, 1.5))}


def _target(rng, fast=False):
    """Two distinct oscillators (distinct frequencies and damping ratios, so swapping them shows)."""
    if fast:
        w1, w2 = float(rng.uniform(60.0, 120.0)), float(rng.uniform(15.0, 40.0))
    else:
        w1, w2 = float(rng.uniform(8.0, 20.0)), float(rng.uniform(2.0, 6.0))
    xi1, xi2 = float(rng.uniform(0.3, 0.55)), float(rng.uniform(0.65, 0.95))
    return {"omega1": w1, "omega2": w2, "xi1": xi1, "xi2": xi2}


def _plant(params):
    return FlexibleJoint(**{key: params[key] for key in _KEYS})


def _gains_tol(K):
    return {"rtol": 1e-5, "atol": 1e-7 * float(np.abs(K).max())}


def _as_vector(got, n, what, inputs):
    arr = np.asarray(got) if isinstance(got, (list, tuple, np.ndarray)) else None
    if arr is None or arr.dtype.kind not in "biufc" or arr.size != n:
        fail(f"expected {n} numbers (a 1-D array or a 1 x {n} matrix), got {got!r:.200}", what=what, inputs=inputs)
    return arr.reshape(n)


# ---------------------------------------------------------------------------------------------
# flexible_joint_matrices(params) -> (A, B)
# ---------------------------------------------------------------------------------------------

def _float_matrix(x, what, inputs):
    """``x`` as a float array, or a failure naming what came back (a nested tuple cannot be converted)."""
    try:
        return np.asarray(x, dtype=float)
    except (TypeError, ValueError):
        fail(f"expected a matrix of numbers, got a {type(x).__name__}: {x!r:.200}", what=what, inputs=inputs)


def _check_matrices(student, params):
    inputs = {"params": params}
    got = student.call("flexible_joint_matrices", params)
    if not (isinstance(got, (tuple, list)) and len(got) == 2):
        fail("expected a pair (A, B)", what="state-space matrices", inputs=inputs)
    A, B = got
    plant = _plant(params)
    expect_close(_float_matrix(A, "A", inputs), plant.A, rtol=1e-7, atol=1e-12 * float(np.abs(plant.A).max()),
                 what="A for the state [q, q', theta, theta'] (4 x 4, within 1e-7 relative)", inputs=inputs,
                 hint="Row 2 is the link's acceleration (divide by m), row 4 the motor's (divide by b); "
                      "the spring pulls each inertia towards the other.")
    B = _float_matrix(B, "B", inputs)
    if B.size != 4:
        fail(f"expected B with 4 entries (shape (4, 1)), got shape {B.shape}", what="input matrix B", inputs=inputs)
    expect_close(B.reshape(4, 1), plant.B, rtol=1e-7, atol=1e-12 * float(np.abs(plant.B).max()),
                 what="B (4 x 1): the torque acts on the motor",
                 inputs=inputs, hint="The torque u enters b theta'' = ... + u, so its entry is divided by b.")


@check("flexible_joint_matrices", points=1)
def test_matrices_public(student, rng):
    _check_matrices(student, _moderate_params(rng))


#: Joints every student gets: an undamped link on a damped motor, and a link heavier than its motor.
_EDGE_PARAMS = ({"m": 0.3, "b": 0.12, "k": 25.0, "d_q": 0.0, "d_theta": 0.4},
                {"m": 2.5, "b": 0.2, "k": 40.0, "d_q": 0.15, "d_theta": 0.05})


@check("flexible_joint_matrices", points=2, hidden=True)
def test_matrices_hidden(student, rng):
    _check_matrices(student, _moderate_params(rng))
    _check_matrices(student, _finger_params(rng))
    for params in _EDGE_PARAMS:
        _check_matrices(student, dict(params))


# ---------------------------------------------------------------------------------------------
# placement_gains(params, omega1, omega2, xi1, xi2) -> K
# ---------------------------------------------------------------------------------------------

def _check_placement(student, params, target):
    inputs = {"params": params, **target}
    got = student.call("placement_gains", params, target["omega1"], target["omega2"], target["xi1"], target["xi2"])
    K = _as_vector(got, 4, "pole-placement gains K", inputs)
    plant = _plant(params)
    achieved = plant.closed_loop_poles(K)
    expect_close(achieved, two_oscillator_poles(**target), rtol=1e-4, atol=1e-6, sort="complex",
                 what="poles of A - B K with your gains (they should be the two target oscillators)", inputs=inputs,
                 hint="With u = -K x the closed loop is A - B K. Match the coefficients of det(sI - A + BK) with "
                      "(s^2 + 2 xi1 w1 s + w1^2)(s^2 + 2 xi2 w2 s + w2^2), one xi per oscillator.")
    expected = plant.pole_placement_gains(**target)
    expect_close(K, expected, what="gains K of u = -K x", inputs=inputs, **_gains_tol(expected))


@check("placement_gains", points=2)
def test_placement_public(student, rng):
    _check_placement(student, _moderate_params(rng), _target(rng))


@check("placement_gains", points=3, hidden=True)
def test_placement_hidden(student, rng):
    _check_placement(student, _moderate_params(rng), _target(rng))
    # the finger of Table 12.1: huge, nearly opposite gains; compare the gains (the poles are too sensitive)
    params, target = _finger_params(rng), _target(rng, fast=True)
    inputs = {"params": params, **target}
    got = student.call("placement_gains", params, target["omega1"], target["omega2"], target["xi1"], target["xi2"])
    K = _as_vector(got, 4, "pole-placement gains K", inputs)
    expected = _plant(params).pole_placement_gains(**target)
    expect_close(K, expected, what="gains K of u = -K x for a finger-like joint", inputs=inputs, **_gains_tol(expected))
    # the first oscillator may be the slower one
    target = _target(rng)
    target["omega1"], target["omega2"] = target["omega2"], target["omega1"]
    _check_placement(student, dict(_EDGE_PARAMS[1]), target)


# ---------------------------------------------------------------------------------------------
# closed_loop_poles(params, K) -> poles
# ---------------------------------------------------------------------------------------------

def _random_gains(rng, params):
    # stabilising by construction is not needed: poles of any loop must be right
    return [float(v) for v in rng.normal(size=4) * [params["k"], 1.0, params["k"], 1.0]]


def _check_poles(student, params, K):
    inputs = {"params": params, "K": K}
    got = student.call("closed_loop_poles", params, K)
    poles = _as_vector(got, 4, "closed-loop poles", inputs)
    expect_close(poles.astype(complex), _plant(params).closed_loop_poles(K), rtol=1e-6, atol=1e-8, sort="complex",
                 what="eigenvalues of the closed loop A - B K", inputs=inputs,
                 hint="u = -K x turns x' = A x + B u into x' = (A - B K) x; B K is a 4 x 4 outer product.")


@check("closed_loop_poles", points=1)
def test_poles_public(student, rng):
    params = _moderate_params(rng)
    _check_poles(student, params, _random_gains(rng, params))


@check("closed_loop_poles", points=2, hidden=True)
def test_poles_hidden(student, rng):
    for _ in range(2):
        params = _moderate_params(rng)
        _check_poles(student, params, _random_gains(rng, params))
    params = _moderate_params(rng)
    _check_poles(student, params, [float(v) for v in _plant(params).lqr_gains(np.eye(4), 1.0)])
    # the open loop (a pole at exactly 0) and gains on the motor states only
    _check_poles(student, params, [0.0, 0.0, 0.0, 0.0])
    _check_poles(student, params, [0.0, 0.0, float(rng.uniform(1.0, 5.0)), float(rng.uniform(0.1, 1.0))])


# ---------------------------------------------------------------------------------------------
# perturbed_poles(params, K, k_real) -> poles of the real plant under the design gains
# ---------------------------------------------------------------------------------------------

def _check_perturbed(student, params, target, rng, factor=None):
    K = [float(v) for v in _plant(params).pole_placement_gains(**target)]
    if factor is None:
        factor = 1.0 + rng.choice([-1.0, 1.0]) * rng.uniform(0.05, 0.3)
    k_real = float(params["k"] * factor)
    inputs = {"params": params, "K": K, "k_real": k_real}
    got = student.call("perturbed_poles", params, K, k_real)
    poles = _as_vector(got, 4, "poles of the real plant", inputs)
    real = _plant({**params, "k": k_real})
    expect_close(poles.astype(complex), real.closed_loop_poles(K), rtol=1e-6, atol=1e-8, sort="complex",
                 what="eigenvalues of A_real - B K (design gains, real stiffness)", inputs=inputs,
                 hint="Keep the gains K; rebuild A with k_real everywhere the stiffness appears (link and motor rows).")


@check("perturbed_poles", points=1)
def test_perturbed_public(student, rng):
    _check_perturbed(student, _moderate_params(rng), _target(rng), rng)


@check("perturbed_poles", points=2, hidden=True)
def test_perturbed_hidden(student, rng):
    for _ in range(2):
        _check_perturbed(student, _moderate_params(rng), _target(rng), rng)
    _check_perturbed(student, _moderate_params(rng), _target(rng), rng, factor=2.0)
    _check_perturbed(student, _moderate_params(rng), _target(rng), rng, factor=1.0)


# ---------------------------------------------------------------------------------------------
# lqr_gains(params, Q, R) -> K
# ---------------------------------------------------------------------------------------------

def _random_costs(rng):
    Q = np.diag([float(10 ** rng.uniform(-1, 1.5)), float(10 ** rng.uniform(-2, 0)),
                 float(10 ** rng.uniform(-1, 1.5)), float(10 ** rng.uniform(-2, 0))])
    return Q, float(10 ** rng.uniform(-2.5, 0.5))


def _check_lqr(student, params, Q, R):
    inputs = {"params": params, "Q": Q, "R": R}
    got = student.call("lqr_gains", params, Q, R)
    K = _as_vector(got, 4, "LQR gains K", inputs)
    plant = _plant(params)
    worst = float(plant.closed_loop_poles(K).real.max())
    expect_true(worst < 0,
                "the LQR loop A - B K must be stable, but with your gains some poles have a positive real part "
                f"(the largest is {worst:.4g} 1/s; is the sign of u = -K x right?)", what="LQR gains", inputs=inputs)
    expected = plant.lqr_gains(Q, R)
    expect_close(K, expected, what="LQR gains K = R^-1 B^T S of u = -K x", inputs=inputs, **_gains_tol(expected),
                 hint="S solves S A + A^T S - S B R^-1 B^T S + Q = 0 (scipy.linalg.solve_continuous_are(A, B, Q, R)).")


@check("lqr_gains", points=2)
def test_lqr_public(student, rng):
    Q, R = _random_costs(rng)
    _check_lqr(student, _moderate_params(rng), Q, R)


@check("lqr_gains", points=3, hidden=True)
def test_lqr_hidden(student, rng):
    Q, R = _random_costs(rng)
    _check_lqr(student, _moderate_params(rng), Q, R)
    _check_lqr(student, _finger_params(rng), TABLE_13_1_Q, float(TABLE_13_1_R * 10 ** rng.uniform(-2, 2)))
    # a coupled state cost (symmetric, positive definite) and input costs far from 1
    L = rng.normal(size=(4, 4))
    Q_coupled = L @ L.T + 0.1 * np.eye(4)
    params = _moderate_params(rng)
    _check_lqr(student, params, Q_coupled, 1e-4)
    _check_lqr(student, params, Q_coupled, 1e2)


# ---------------------------------------------------------------------------------------------
# setpoint_response(params, K, q_des, t) -> (x, u)
# ---------------------------------------------------------------------------------------------

def _check_response(student, params, Q, R, q_des, t_end, even=True):
    plant = _plant(params)
    K = [float(v) for v in plant.lqr_gains(Q, R)]
    if even:
        t = np.linspace(0.0, t_end, 201)
        grid = f"linspace(0, {t_end:.4g}, 201)"
    else:       # denser at the start, where the response is fast
        t = t_end * np.linspace(0.0, 1.0, 81) ** 2
        grid = f"{t_end:.4g} * linspace(0, 1, 81)**2 (unevenly spaced)"
    inputs = {"params": params, "K": K, "q_des": q_des, "t": grid}
    got = student.call("setpoint_response", params, K, q_des, t)
    if not (isinstance(got, (tuple, list)) and len(got) == 2):
        fail("expected a pair (x, u)", what="set-point response", inputs=inputs)
    x, u = (np.asarray(v) for v in got)
    if x.shape != (t.size, 4):
        fail(f"expected x with one row per time point and 4 columns, shape ({t.size}, 4); got shape {x.shape}",
             what="states of the set-point response", inputs=inputs)
    ref = plant.setpoint_response(K, q_des, t)
    x_ref, u_ref = ref.x, ref.u
    # 1 % of each signal's range: loose enough for an ODE solver at its default tolerances,
    # far tighter than any wrong set point, sign or feedback
    scale_x = np.abs(x_ref).max(axis=0)
    scale_u = float(np.abs(u_ref).max())
    expect_close(x[-1, [0, 2]], x_ref[-1, [0, 2]], rtol=1e-2, atol=1e-2 * abs(q_des),
                 what="link and motor positions at the end (both should reach q_des)", inputs=inputs,
                 hint="Feed back the error: u = -K (x - x_des) with x_des = [q_des, 0, q_des, 0].")
    x = np.asarray(x, dtype=float)
    expect_close(x / scale_x, x_ref / scale_x, rtol=0.0, atol=1e-2,
                 what="states x(t), one row per time point, each column divided by its largest magnitude",
                 inputs=inputs)
    expect_close(np.asarray(u, dtype=float).reshape(-1) / scale_u, u_ref / scale_u, rtol=0.0, atol=1e-2,
                 what="motor torque u(t) = -K (x(t) - x_des), divided by its largest magnitude", inputs=inputs,
                 hint="u is what the controller commands: -K (x - x_des), not +K (x - x_des).")


@check("setpoint_response", points=2)
def test_response_public(student, rng):
    Q, R = _random_costs(rng)
    _check_response(student, _moderate_params(rng), Q, R, float(rng.uniform(0.2, 1.0)), t_end=8.0)


@check("setpoint_response", points=3, hidden=True)
def test_response_hidden(student, rng):
    Q, R = _random_costs(rng)
    _check_response(student, _moderate_params(rng), Q, R, float(-rng.uniform(0.2, 1.0)), t_end=8.0)
    _check_response(student, _finger_params(rng), TABLE_13_1_Q, TABLE_13_1_R, float(rng.uniform(0.05, 0.2)),
                    t_end=0.4)
    Q, R = _random_costs(rng)
    _check_response(student, _moderate_params(rng), Q, R, float(rng.uniform(0.2, 1.0)), t_end=8.0, even=False)


# ---------------------------------------------------------------------------------------------
# worst_real_parts(params, K, k_values) -> largest real part of the poles for each real stiffness
# ---------------------------------------------------------------------------------------------

def _check_worst(student, params, K, k_values):
    inputs = {"params": params, "K": K, "k_values": k_values}
    got = student.call("worst_real_parts", params, K, k_values)
    worst = _as_vector(got, len(k_values), "largest real parts", inputs)
    ref = _plant(params).root_locus(K, "k", k_values).real.max(axis=1)
    expect_close(worst.astype(float), ref, rtol=1e-6, atol=1e-8,
                 what="for each real stiffness, the largest real part of the closed-loop poles", inputs=inputs,
                 hint="For every k in k_values: rebuild A with that k, keep K, take max(Re(eig(A - B K))).")


def _k_values(params, rng, n):
    return [float(v) for v in params["k"] * np.sort(rng.uniform(0.5, 1.8, size=n))]


@check("worst_real_parts", points=1)
def test_worst_public(student, rng):
    params = _moderate_params(rng)
    K = [float(v) for v in _plant(params).pole_placement_gains(**_target(rng))]
    _check_worst(student, params, K, _k_values(params, rng, 5))


@check("worst_real_parts", points=2, hidden=True)
def test_worst_hidden(student, rng):
    params = _moderate_params(rng)
    Q, R = _random_costs(rng)
    _check_worst(student, params, [float(v) for v in _plant(params).lqr_gains(Q, R)], _k_values(params, rng, 6))
    params = _moderate_params(rng)
    K = [float(v) for v in _plant(params).pole_placement_gains(**_target(rng))]
    _check_worst(student, params, K, _k_values(params, rng, 6))
    _check_worst(student, params, K, _k_values(params, rng, 1))
