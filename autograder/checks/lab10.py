"""Checks of lab 10, "Observers and output feedback": every expected value comes from course.models.observer.

Input design
------------
Every plant is a flexible joint (``course.models.flexible_joint.FlexibleJoint``) handed to the student as plain
arrays ``A`` (4 x 4), ``B`` (4 x 1) and an output row ``C`` (1 x 4); the state is ``[q, q', theta, theta']``.

* Drawn per student (the check's rng): a joint with parameters of similar size (so every entry of ``A`` matters),
  ``m`` in [0.2, 1], ``b`` in [0.05, 0.5], ``k`` in [10, 60], dampings in [0.05, 0.5]; observer poles as two
  distinct real poles and one complex pair, all within a factor of 3 of the example's speed (5-15 1/s);
  controller gains from an LQR with a random diagonal cost; initial states and estimates.
* Fixed edge cases every student gets (hidden checks):
  - a **nearly unobservable** pair: the same joint with a spring of ``k = 1e-3`` Nm/rad (det O = k^2/b^2 is tiny,
    the rank is still 4, the observer gains are huge);
  - an **unobservable** pair: the motor *speed* as the only output (the rigid rotation is invisible, rank 3);
  - a 3-state plant (a motor with a current lag), so a loop written for 4 states shows;
  - **repeated** requested poles (all four at one value, and two repeated complex pairs), which
    ``scipy.signal.place_poles`` refuses; compared through the characteristic polynomial of ``A - L C``;
  - poles **far from the example's**: thirty times faster, and slower than the plant's own modes.
* The link angle as output (observable, other gains) in the hidden observability checks.
"""
import numpy as np

from autograder.framework import check, expect_close, expect_equal, expect_true, fail, format_value, kind_of
from course.models import observer as ob
from course.models.flexible_joint import FlexibleJoint

LAB = "lab10"

#: What the graded functions may not call (enforced while each one runs, see autograder.rules); the lab text
#: states each rule where its task is set. The observer gain is to come from the student's own Ackermann formula
#: or coefficient matching; the observability matrix from its definition.
FORBIDDEN_CALLS = {
    "*": ("course.models", "control.place", "control.acker", "scipy.signal.place_poles", "control.obsv",
          "control.lqe"),
}

MOTOR_ANGLE = [[0.0, 0.0, 1.0, 0.0]]
MOTOR_SPEED = [[0.0, 0.0, 0.0, 1.0]]
LINK_ANGLE = [[1.0, 0.0, 0.0, 0.0]]


# ---------------------------------------------------------------------------------------------
# random inputs
# ---------------------------------------------------------------------------------------------

def _joint(rng, k=None):
    params = {"m": float(rng.uniform(0.2, 1.0)), "b": float(rng.uniform(0.05, 0.5)),
              "k": float(rng.uniform(10.0, 60.0)) if k is None else float(k),
              "d_q": float(rng.uniform(0.05, 0.5)), "d_theta": float(rng.uniform(0.05, 0.5))}
    return FlexibleJoint(**params)


def _motor_with_lag(rng):
    """A 3-state plant: motor angle, speed and a first-order torque lag (not a flexible joint)."""
    a, tau, g = float(rng.uniform(0.5, 3.0)), float(rng.uniform(0.05, 0.3)), float(rng.uniform(1.0, 5.0))
    A = np.array([[0.0, 1.0, 0.0], [0.0, -a, g], [0.0, 0.0, -1.0 / tau]])
    B = np.array([[0.0], [0.0], [1.0 / tau]])
    return A, B, np.array([[1.0, 0.0, 0.0]])


def _poles(rng, scale=1.0):
    """Two distinct real poles and a complex pair, of order 5-15 1/s times ``scale``."""
    r1, r2 = sorted(rng.uniform(5.0, 15.0, size=2))
    sigma, omega = float(rng.uniform(4.0, 10.0)), float(rng.uniform(2.0, 8.0))
    poles = [-r1, -r2 - 1.0, complex(-sigma, omega), complex(-sigma, -omega)]
    return [complex(p) * scale if isinstance(p, complex) else float(p) * scale for p in poles]


def _arrays(plant, C):
    return plant.A.tolist(), plant.B.tolist(), [list(map(float, np.ravel(C)))]


def _pole_text(poles):
    return [complex(p) if complex(p).imag else float(complex(p).real) for p in poles]


def _as_vector(got, n, what, inputs):
    arr = np.asarray(got) if isinstance(got, (list, tuple, np.ndarray)) else None
    if arr is None or arr.dtype.kind not in "biuf" or arr.size != n:
        fail(f"expected {n} real numbers (a 1-D array or an {n} x 1 column), got {got!r:.200}", what=what,
             inputs=inputs)
    return arr.astype(float).reshape(n)


# ---------------------------------------------------------------------------------------------
# observability_matrix(A, C) -> O
# ---------------------------------------------------------------------------------------------

def _check_obsv(student, A, C):
    inputs = {"A": A, "C": C}
    n = len(A)
    got = student.call("observability_matrix", A, C)
    arr = np.asarray(got) if isinstance(got, (list, tuple, np.ndarray)) else None
    if arr is None or arr.dtype.kind not in "biuf" or arr.shape != (n, n):
        fail(f"expected an {n} x {n} array, got {got!r:.200}", what="observability matrix", inputs=inputs)
    expected = ob.observability_matrix(A, C)
    scale = np.abs(expected).max(axis=1, keepdims=True)       # rows differ by powers of A: compare row by row
    expect_close(arr / scale, expected / scale, rtol=1e-9, atol=1e-12,
                 what="observability matrix, each row divided by its largest entry", inputs=inputs,
                 hint="Row i is C A^i (i = 0 ... n-1): C times the matrix power, not an entry-wise power, "
                      "and C on the left of A.")


@check("observability_matrix", points=1)
def test_obsv_public(student, rng):
    _check_obsv(student, *[_arrays(_joint(rng), MOTOR_ANGLE)[i] for i in (0, 2)])


@check("observability_matrix", points=2, hidden=True)
def test_obsv_hidden(student, rng):
    A, _, C = _arrays(_joint(rng), LINK_ANGLE)
    _check_obsv(student, A, C)
    A3, _, C3 = _motor_with_lag(rng)
    _check_obsv(student, A3.tolist(), C3.tolist())


# ---------------------------------------------------------------------------------------------
# observability_rank(A, C) -> int
# ---------------------------------------------------------------------------------------------

def _check_rank(student, A, C, expected, what):
    inputs = {"A": A, "C": C}
    got = student.call("observability_rank", A, C)
    if isinstance(got, (bool, np.bool_)) or not isinstance(got, (int, np.integer)):
        fail(f"expected an integer rank, got {kind_of(got)}: {format_value(got, 100)}", what=what, inputs=inputs)
    expect_equal(int(got), expected, what=what, inputs=inputs,
                 hint="The rank of the observability matrix (np.linalg.matrix_rank), not of A; a rank smaller "
                      "than n means some motion leaves no trace in the output.")


@check("observability_rank", points=1)
def test_rank_public(student, rng):
    plant = _joint(rng)
    A, _, C = _arrays(plant, MOTOR_ANGLE)
    _check_rank(student, A, C, ob.observability_rank(A, C), "rank with the motor angle measured")


@check("observability_rank", points=2, hidden=True)
def test_rank_hidden(student, rng):
    plant = _joint(rng)
    A, _, C = _arrays(plant, MOTOR_SPEED)
    _check_rank(student, A, C, ob.observability_rank(A, C), "rank with the motor speed only (3: unobservable)")
    soft = _joint(rng, k=1e-3)
    A, _, C = _arrays(soft, MOTOR_ANGLE)
    _check_rank(student, A, C, ob.observability_rank(A, C), "rank of a nearly unobservable joint (k = 1e-3 Nm/rad)")
    A3, _, C3 = _motor_with_lag(rng)
    _check_rank(student, A3.tolist(), C3.tolist(), ob.observability_rank(A3, C3), "rank of a 3-state motor")


# ---------------------------------------------------------------------------------------------
# observer_gain(A, C, poles) -> L
# ---------------------------------------------------------------------------------------------

def _check_gain(student, A, C, poles, what):
    inputs = {"A": A, "C": C, "poles": _pole_text(poles)}
    n = len(A)
    got = student.call("observer_gain", A, C, list(poles))
    L = _as_vector(got, n, "observer gain L", inputs)
    A_arr, C_arr = np.asarray(A, dtype=float), np.asarray(C, dtype=float)
    wanted = ob.monic_coefficients(poles)
    achieved = np.poly(A_arr - np.outer(L, C_arr))
    # coefficients, not eigenvalues: repeated poles are too sensitive to compare one by one
    expect_close(achieved / wanted, np.ones_like(wanted), rtol=0.0, atol=1e-6,
                 what=f"characteristic polynomial of A - L C ({what}), each coefficient divided by the wanted one",
                 inputs=inputs,
                 hint="The error obeys e' = (A - L C) e. Ackermann: L = phi(A) O^-1 e_n with phi the wanted "
                      "characteristic polynomial, O the observability matrix and e_n the last unit vector.")
    expected = ob.ackermann_observer_gain(A_arr, C_arr, poles)
    expect_close(L, expected, rtol=1e-6, atol=1e-9 * float(np.abs(expected).max()),
                 what=f"observer gain L ({what})", inputs=inputs)


@check("observer_gain", points=3)
def test_gain_public(student, rng):
    A, _, C = _arrays(_joint(rng), MOTOR_ANGLE)
    _check_gain(student, A, C, _poles(rng), "distinct poles")


@check("observer_gain", points=4, hidden=True, timeout=20.0)
def test_gain_hidden(student, rng):
    plant = _joint(rng)
    A, _, C = _arrays(plant, MOTOR_ANGLE)
    _check_gain(student, A, C, _poles(rng), "distinct poles")
    r = float(rng.uniform(6.0, 12.0))
    _check_gain(student, A, C, [-r] * 4, "one pole repeated four times")
    s, w = float(rng.uniform(3.0, 6.0)), float(rng.uniform(1.0, 4.0))
    _check_gain(student, A, C, [complex(-s, w), complex(-s, -w)] * 2, "a complex pair repeated")
    _check_gain(student, A, C, _poles(rng, scale=30.0), "poles thirty times faster than the example's")
    _check_gain(student, A, C, _poles(rng, scale=0.05), "poles slower than the plant's own")
    soft = _joint(rng, k=1e-3)
    A, _, C = _arrays(soft, MOTOR_ANGLE)
    _check_gain(student, A, C, _poles(rng), "a nearly unobservable joint, k = 1e-3 Nm/rad")
    A3, _, C3 = _motor_with_lag(rng)
    _check_gain(student, A3.tolist(), C3.tolist(), _poles(rng)[1:], "a 3-state motor")


# ---------------------------------------------------------------------------------------------
# simulate_observer_loop(A, B, C, K, L, x0, xhat0, t) -> (x, xhat)
# ---------------------------------------------------------------------------------------------

def _loop_inputs(rng, plant, C, scale=1.0):
    K = plant.lqr_gains(np.diag(rng.uniform(0.5, 5.0, size=4)), float(rng.uniform(0.05, 1.0)))
    L = ob.ackermann_observer_gain(plant.A, C, _poles(rng, scale))
    x0 = [round(float(v), 3) for v in rng.uniform(-0.5, 0.5, size=4)]
    xhat0 = [round(float(v), 3) for v in rng.uniform(-0.5, 0.5, size=4)] if rng.uniform() < 0.5 else [0.0] * 4
    return [float(v) for v in K], [float(v) for v in L], x0, xhat0


def _check_loop(student, A, B, C, K, L, x0, xhat0, t_end, n_t=201):
    t = np.linspace(0.0, t_end, n_t)
    inputs = {"A": A, "B": B, "C": C, "K": K, "L": L, "x0": x0, "xhat0": xhat0, "t": f"linspace(0, {t_end:g}, {n_t})"}
    n = len(A)
    got = student.call("simulate_observer_loop", A, B, C, K, L, x0, xhat0, t)
    if not (isinstance(got, (tuple, list)) and len(got) == 2):
        fail("expected a pair (x, xhat)", what="closed-loop simulation with the observer", inputs=inputs)
    x, xhat = (np.asarray(v) for v in got)
    for name, arr in (("x", x), ("xhat", xhat)):
        if arr.dtype.kind not in "biuf" or arr.shape != (n_t, n):
            fail(f"expected {name} of shape ({n_t}, {n}), one row per time point; got {arr.dtype} {arr.shape}",
                 what="closed-loop simulation with the observer", inputs=inputs)
    x, xhat = x.astype(float), xhat.astype(float)
    ref = ob.simulate_output_feedback(A, B, C, K, L, x0, xhat0, t)
    x_ref, xhat_ref = ref.x, ref.xhat
    C_arr = np.asarray(C, dtype=float)
    e0 = float(np.abs(np.asarray(x0) - np.asarray(xhat0)).max())
    if e0 > 0:
        # the property the lab is about, in plain words, before the detailed comparison
        expect_true(float(np.abs(x[-1] - xhat[-1]).max()) < 1e-2 * e0,
                    f"the estimate error at the end is {np.abs(x[-1] - xhat[-1]).max():.3g}, not below 1 % of the "
                    f"initial {e0:.3g}: with stable observer poles x - xhat must die out",
                    what="estimate error x - xhat at the last time point", inputs=inputs)
    scale = np.maximum(np.abs(x_ref).max(axis=0), 1e-12)
    # 0.5 % of each state's range: loose enough for an ODE solver at default tolerances, far tighter than a slip
    expect_close(x / scale, x_ref / scale, rtol=0.0, atol=5e-3,
                 what="plant states x(t), each column divided by its largest magnitude", inputs=inputs,
                 hint="The controller feeds back the estimate, u = -K xhat, not the true state.")
    expect_close(xhat / scale, xhat_ref / scale, rtol=0.0, atol=5e-3,
                 what="estimates xhat(t), each column divided by the largest magnitude of the true state", inputs=inputs,
                 hint="xhat' = A xhat + B u + L (y - C xhat) with y = C x: the model, the input, and the correction.")
    y, yhat = x @ C_arr.T, xhat @ C_arr.T
    expect_close(yhat[-n_t // 4:], y[-n_t // 4:], rtol=0.0,
                 atol=1e-2 * max(float(np.abs(x_ref @ C_arr.T).max()), 1e-12),
                 what="predicted output C xhat over the last quarter of the run (it should follow y = C x)",
                 inputs=inputs)


@check("simulate_observer_loop", points=2)
def test_loop_public(student, rng):
    plant = _joint(rng)
    A, B, C = _arrays(plant, MOTOR_ANGLE)
    _check_loop(student, A, B, C, *_loop_inputs(rng, plant, C), t_end=4.0)


@check("simulate_observer_loop", points=3, hidden=True, timeout=20.0)
def test_loop_hidden(student, rng):
    plant = _joint(rng)
    A, B, C = _arrays(plant, MOTOR_ANGLE)
    K, L, x0, _ = _loop_inputs(rng, plant, C)
    _check_loop(student, A, B, C, K, L, x0, [0.0] * 4, t_end=4.0)          # the observer starts from nothing
    K, L, x0, xhat0 = _loop_inputs(rng, plant, C, scale=5.0)
    _check_loop(student, A, B, C, K, L, x0, [v + 0.1 for v in x0], t_end=2.0)
    A3, B3, C3 = _motor_with_lag(rng)
    p = _poles(rng)[1:]
    L3 = [float(v) for v in ob.ackermann_observer_gain(A3, C3, p)]
    K3 = [float(v) for v in rng.uniform(0.5, 2.0, size=3)]
    closed = np.linalg.eigvals(A3 - B3 @ np.array([K3]))
    if closed.real.max() >= 0:                                              # keep the 3-state loop stable
        K3 = [0.0, 0.0, 0.0]
    _check_loop(student, A3.tolist(), B3.tolist(), C3.tolist(), K3, L3, [0.2, 0.0, 0.0], [0.0, 0.0, 0.0], t_end=4.0)
