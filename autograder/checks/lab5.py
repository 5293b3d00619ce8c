"""Checks of lab 5, "Tendon-driven finger": every expected value comes from course.models.tendon_finger.

Precision
---------
Torques are compared to 1e-7 relative (float32 arithmetic passes), tendon forces and margins to
1e-6 relative; a margin is compared with an absolute floor of 1e-12 N m s/rad, far below the real
finger's margins (about 1e-6). Every listed mistake changes a result by far more.

Input design (per graded function: what every student gets, and what is drawn per student)
-------------------------------------------------------------------------------------------
``impedance_torque`` (B)
    Drawn: one joint with scalar gains, two joints with a diagonal stiffness and a full symmetric
    damping (catches element-wise products and diagonal-only gains), velocities of both signs.
    Fixed: three joints with full stiffness and damping matrices, and a joint at rest on its target
    (exactly 0).
``tendon_forces`` (C)
    Drawn: a tendon pair, three tendons on two joints with unequal moment arms; torques the
    pretension carries and torques it cannot (alpha must rise). Fixed: four tendons on three joints
    (a general coupling with a positive null direction), zero torque (pure pretension: the smallest
    force is the pretension), and a pretension of 100 N on a tiny torque.
``cascade_condition`` (E)
    Drawn: random Kd, P, G of 1 or 2 joints; G scaled to 0.7, 0.8 and 1.3 of the boundary (both
    verdicts near it). Fixed: the real finger (Kd_imp = 2.4e-5 N m s/rad, P of 5 mm pulleys) on
    both sides of the boundary, and Kd_imp given as a Python float (the text allows a scalar).
``cascade_G`` (F)
    Drawn: small or elongated Kd (its eigenvalues 1e3 apart), P^T P aligned with Kd's weakest
    direction. Fixed: the real finger, and Kd_imp as a Python float.
``tendon_force_torque`` (A) and ``singular_perturbation_holds`` (D)
    Their control law and test are being changed with issue 16 (items 5 and 3); their input design
    is written with that change.
"""
import numpy as np

from autograder.framework import check, expect_close, expect_true, fail
from course.models import tendon_finger as tf

LAB = "lab5"

#: What the graded functions may not call (enforced while each one runs, see autograder.rules); the lab
#: text states the rule: the simulator comes from course.models.tendon_finger, the laws are the student's.
FORBIDDEN_CALLS = {
    "*": ("course.models",),
}


# ---------------------------------------------------------------------------------------------
# random inputs
# ---------------------------------------------------------------------------------------------

def _force_inputs(rng, m=2):
    """A motor state near a tendon target, with velocities of both signs so friction matters."""
    r = rng.uniform(3e-3, 8e-3, m)
    theta = rng.uniform(-1.0, 1.0, m)
    return {
        "theta": theta,
        "theta_dot": rng.choice([-1.0, 1.0], m) * rng.uniform(0.5, 5.0, m),
        "theta_des": theta + rng.uniform(-0.05, 0.05, m),
        # the motor motion that keeps the stretch constant while the joint moves (E^-1 P q'), of either sign
        "theta_dot_des": rng.choice([-1.0, 1.0], m) * rng.uniform(0.5, 5.0, m),
        "f_des": rng.uniform(5.0, 40.0, m),
        "pulley": r,
        "Kp": float(rng.uniform(500.0, 5000.0)),
        "Kd": float(rng.uniform(5.0, 50.0)),
        "viscous": float(rng.uniform(5e-4, 5e-3)),
        "coulomb": float(rng.uniform(0.005, 0.05)),
    }


def _reference_force_torque(a):
    b_hat = tf.friction_compensation(a["theta_dot"], a["pulley"], a["viscous"], a["coulomb"])
    return tf.force_control_torque(a["theta"], a["theta_dot"], a["theta_des"], a["f_des"], a["pulley"],
                                   a["Kp"], a["Kd"], b_hat, theta_dot_des=a["theta_dot_des"])


def _impedance_inputs(rng, n):
    A = rng.normal(size=(n, n))
    return {
        "q": rng.uniform(-0.5, 0.5, n),
        "q_dot": rng.choice([-1.0, 1.0], n) * rng.uniform(0.5, 3.0, n),
        "q_des": rng.uniform(-0.5, 0.5, n),
        "Kp_imp": np.diag(rng.uniform(1e-3, 1e-1, n)) if n > 1 else float(rng.uniform(1e-3, 1e-1)),
        "Kd_imp": (A @ A.T * 1e-4 + np.eye(n) * 1e-4) if n > 1 else float(rng.uniform(1e-5, 1e-3)),
    }


def _coupling(rng, kind):
    """Coupling matrices m x n with a positive null-space direction (every tendon can keep pulling)."""
    if kind == "pair":
        r = float(rng.uniform(3e-3, 8e-3))
        return np.array([[r], [-r]])
    # three tendons on two joints: two flexors with different moment arms, one extensor over both
    a = rng.uniform(4e-3, 8e-3, 2)
    b = rng.uniform(1e-3, 3e-3)
    return np.array([[a[0], 0.0], [b, a[1]], [-(a[0] + b) * rng.uniform(0.9, 1.1), -a[1] * rng.uniform(0.9, 1.1)]])


def _controller(rng, pretension=None):
    """A two-time-scale controller on the kit's finger with randomised gains."""
    fg = tf.default_finger()
    w = float(rng.uniform(600.0, 1300.0))
    Kp, Kd = tf.force_gains_for_bandwidth(fg, w)
    Kpi, Kdi = tf.impedance_gains(fg, float(rng.uniform(1e-3, 8e-3)), float(rng.uniform(0.2, 0.5)))
    f0 = float(rng.uniform(5.0, 60.0)) if pretension is None else pretension
    return tf.FingerController(fg, Kp, Kd, Kpi, Kdi, pretension=f0)


def _cascade_inputs(rng, n, m):
    A = rng.normal(size=(n, n))
    Kd = A @ A.T + rng.uniform(0.05, 0.5) * np.eye(n)
    P = rng.normal(size=(m, n))
    C = rng.normal(size=(m, m))
    G = C @ C.T + rng.uniform(0.05, 0.5) * np.eye(m)
    return Kd, P, G


# ---------------------------------------------------------------------------------------------
# A. tendon force PD law
# ---------------------------------------------------------------------------------------------

_FORCE_ARGS = ("theta", "theta_dot", "theta_des", "theta_dot_des", "f_des", "pulley", "Kp", "Kd", "viscous",
               "coulomb")


def _check_force(student, a):
    got = student.call("tendon_force_torque", *[a[k] for k in _FORCE_ARGS])
    expect_close(got, _reference_force_torque(a), rtol=1e-8, atol=1e-12, what="motor torques tau_m in N m",
                 inputs=a, function="tendon_force_torque",
                 hint="Inside the bracket everything is a tendon force (N): the feedforward f_des, the PD terms "
                      "(the damping acts on theta_dot_des - theta_dot, not on theta_dot alone), and the friction "
                      "estimate (viscous theta' + coulomb sign(theta')) divided by the pulley radius; E^T turns the "
                      "bracket into torques.")


@check("tendon_force_torque", points=1)
def test_force_torque_public(student, rng):
    _check_force(student, _force_inputs(rng))


@check("tendon_force_torque", points=2, hidden=True)
def test_force_torque_hidden(student, rng):
    for m in (1, 2, 3):
        _check_force(student, _force_inputs(rng, m))
    # at rest on target only the feedforward is left: tau = r f_des
    a = _force_inputs(rng)
    a["theta_des"], a["theta_dot"], a["theta_dot_des"] = a["theta"].copy(), np.zeros(2), np.zeros(2)
    _check_force(student, a)
    # on target and moving with the joint at constant stretch: the damping term vanishes, friction compensation stays
    a = _force_inputs(rng)
    a["theta_des"], a["theta_dot_des"] = a["theta"].copy(), a["theta_dot"].copy()
    _check_force(student, a)


# ---------------------------------------------------------------------------------------------
# B. joint impedance torque
# ---------------------------------------------------------------------------------------------

def _check_impedance(student, a):
    got = student.call("impedance_torque", a["q"], a["q_dot"], a["q_des"], a["Kp_imp"], a["Kd_imp"])
    expected = tf.impedance_torque(a["q"], a["q_dot"], a["q_des"], a["Kp_imp"], a["Kd_imp"])
    scale = float(np.max(np.abs(expected))) if np.size(expected) else 1.0
    expect_close(got, expected, rtol=1e-7, atol=1e-9 * scale + 1e-15,
                 what="joint torques tau_des in N m (within 1e-7 relative)", inputs=a,
                 function="impedance_torque",
                 hint="The stiffness acts on the position error q_des - q, the damping on the velocity error "
                      "q_dot_des - q_dot (here q_dot_des = 0).")


@check("impedance_torque", points=1)
def test_impedance_public(student, rng):
    _check_impedance(student, _impedance_inputs(rng, 1))


@check("impedance_torque", points=2, hidden=True)
def test_impedance_hidden(student, rng):
    _check_impedance(student, _impedance_inputs(rng, 1))
    _check_impedance(student, _impedance_inputs(rng, 2))
    # three joints with full (coupled) stiffness and damping matrices
    a = _impedance_inputs(rng, 3)
    L = rng.normal(size=(3, 3))
    a["Kp_imp"] = (L @ L.T + 0.5 * np.eye(3)) * 1e-2
    _check_impedance(student, a)
    # at rest on the target: no torque
    a = _impedance_inputs(rng, 2)
    a["q_des"], a["q_dot"] = a["q"].copy(), np.zeros(2)
    _check_impedance(student, a)


# ---------------------------------------------------------------------------------------------
# C. tendon forces from the pseudo-inverse
# ---------------------------------------------------------------------------------------------

def _check_tendon_forces(student, tau, P, pretension):
    inputs = {"tau": tau, "P": P, "pretension": pretension}
    got = student.call("tendon_forces", tau, P, pretension)
    arr = np.asarray(got, dtype=float) if got is not None else None
    if arr is None or arr.shape != (P.shape[0],):
        fail(f"expected one force per tendon, a vector of {P.shape[0]} numbers", what="tendon forces",
             inputs=inputs, function="tendon_forces")
    expect_close(P.T @ arr, tau, rtol=1e-6, atol=1e-9, what="joint torques P^T f produced by your tendon forces",
                 inputs=inputs, function="tendon_forces",
                 hint="The part that makes the torque is pinv(P^T) tau; the pretension must lie in the null space of P^T.")
    expect_true(bool(arr.min() >= -1e-9), f"a tendon cannot push: every force must be >= 0, yours include "
                f"{arr.min():.4g} N", what="tendon forces", inputs=inputs, function="tendon_forces")
    expect_close(arr, tf.tendon_forces(tau, P, pretension), rtol=1e-6, atol=1e-9,
                 what="tendon forces in N (pseudo-inverse part plus alpha h, h > 0 with P^T h = 0 and min(h) = 1, "
                      "alpha = the pretension unless a tendon would go below 0)",
                 inputs=inputs, function="tendon_forces")


@check("tendon_forces", points=1)
def test_tendon_forces_public(student, rng):
    P = _coupling(rng, "pair")
    _check_tendon_forces(student, np.array([rng.uniform(-0.05, 0.05)]), P, float(rng.uniform(10.0, 30.0)))
    P3 = _coupling(rng, "three")
    _check_tendon_forces(student, rng.uniform(-0.02, 0.02, 2), P3, float(rng.uniform(10.0, 30.0)))
    # a torque the pretension alone cannot carry: alpha must be raised
    _check_tendon_forces(student, np.array([-P[0, 0] * rng.uniform(60.0, 120.0)]), P, 10.0)


def _general_coupling(rng, n=3):
    """n + 1 tendons on n joints: a random P whose null direction h (P^T h = 0) has positive entries."""
    h = rng.uniform(0.5, 2.0, n + 1)
    M = rng.normal(size=(n, n + 1)) * 5e-3
    M -= np.outer(M @ h, h) / (h @ h)         # rows orthogonal to h, so P^T h = 0
    return M.T


@check("tendon_forces", points=2, hidden=True)
def test_tendon_forces_hidden(student, rng):
    P4 = _general_coupling(rng)
    _check_tendon_forces(student, rng.uniform(-0.02, 0.02, 3), P4, float(rng.uniform(5.0, 30.0)))
    _check_tendon_forces(student, np.zeros(2), _coupling(rng, "three"), float(rng.uniform(5.0, 30.0)))
    _check_tendon_forces(student, np.array([1e-4]), _coupling(rng, "pair"), 100.0)
    P = _coupling(rng, "pair")
    # a torque so large that the pretension alone would leave one tendon pushing
    _check_tendon_forces(student, np.array([P[0, 0] * rng.uniform(60.0, 120.0)]), P, 20.0)
    P3 = _coupling(rng, "three")
    _check_tendon_forces(student, rng.uniform(-0.02, 0.02, 2), P3, float(rng.uniform(5.0, 30.0)))
    _check_tendon_forces(student, rng.uniform(0.3, 0.6, 2), P3, 5.0)


# ---------------------------------------------------------------------------------------------
# D. is the singular-perturbation assumption valid?
# ---------------------------------------------------------------------------------------------

_SP_ORDER = ("A_closed", "fast_poles", "M", "Kp_imp", "Kd_imp", "D_q", "spectral_radius")


def _sp_case(ctrl):
    """The arrays part D is given for a controller (the kit's verdict inputs), and its pretension.

    Computed once per controller and reused by every call on it (the sampled spectral radius, a
    matrix exponential, is the dear part).
    """
    fg = ctrl.finger
    return {"A_closed": tf.closed_loop_matrix(ctrl), "fast_poles": tf.boundary_layer_poles(ctrl),
            "M": float(fg.link_inertia[0, 0]), "Kp_imp": float(ctrl.Kp_imp), "Kd_imp": float(ctrl.Kd_imp),
            "D_q": float(fg.link_viscous[0]), "spectral_radius": tf.sampled_spectral_radius(ctrl),
            "pretension": float(ctrl.pretension)}


def _sp_verdict(a, min_ratio=tf.SP_MIN_RATIO, max_error=tf.SP_MAX_ERROR):
    """The kit's verdict on a case: ``tf.singular_perturbation_holds`` of its controller, from the same arrays."""
    return tf.singular_perturbation_test(*[a[k] for k in _SP_ORDER], min_ratio=min_ratio, max_error=max_error)


def _check_sp(student, a, min_ratio=tf.SP_MIN_RATIO, max_error=tf.SP_MAX_ERROR):
    order = _SP_ORDER
    inputs = {k: a[k] for k in order}
    inputs.update(A_closed=f"6x6 matrix (pretension {a['pretension']:.1f} N)",
                  fast_poles=np.round(a["fast_poles"], 1), min_ratio=min_ratio, max_error=max_error)
    got = student.call("singular_perturbation_holds", *[a[k] for k in order], min_ratio, max_error)
    if not (isinstance(got, (tuple, list)) and len(got) == 3):
        fail("expected a triple (holds, error, ratio)", what="singular-perturbation verdict", inputs=inputs,
             function="singular_perturbation_holds")
    holds, error, ratio = got
    ok, info = _sp_verdict(a, min_ratio, max_error)
    expect_close(error, info["error"], rtol=1e-6, atol=1e-12,
                 what="slow-pole error: for each reduced-model pole p, the distance to the nearest of the 2 slowest "
                      "closed-loop poles, divided by |p|; the largest of these",
                 inputs=inputs, function="singular_perturbation_holds",
                 hint="The reduced model is M s^2 + (Kd_imp + D_q) s + Kp_imp = 0; 'slowest' means smallest |pole|.")
    expect_close(ratio, info["ratio"], rtol=1e-6, atol=1e-12,
                 what="time-scale ratio: smallest |fast pole| over largest |reduced-model pole|",
                 inputs=inputs, function="singular_perturbation_holds")
    if not isinstance(holds, (bool, np.bool_)):
        fail(f"expected holds to be True or False, got {type(holds).__name__}", what="singular-perturbation verdict",
             inputs=inputs, function="singular_perturbation_holds")
    expect_close(float(bool(holds)), float(ok),
                 what="verdict (1 = holds): ratio >= min_ratio, error <= max_error and spectral_radius < 1",
                 inputs=inputs, function="singular_perturbation_holds",
                 hint="All three conditions are needed; a loop the delay destabilises fails whatever its poles.")


def _stable_controller(rng):
    """A controller whose sampled loop is stable (force loop below the delay's limit)."""
    fg = tf.default_finger()
    Kp, Kd = tf.force_gains_for_bandwidth(fg, float(rng.uniform(900.0, 1050.0)))
    Kpi, Kdi = tf.impedance_gains(fg, float(rng.uniform(2e-3, 6e-3)), float(rng.uniform(0.25, 0.4)))
    return tf.FingerController(fg, Kp, Kd, Kpi, Kdi, pretension=float(rng.uniform(5.0, 30.0)))


def _unstable_controller(rng):
    """A fast force loop at a high pretension: the 333 us delay destabilises it (lab 5's seeded range reaches it)."""
    fg = tf.default_finger()
    Kp, Kd = tf.force_gains_for_bandwidth(fg, float(rng.uniform(1250.0, 1350.0)))
    Kpi, Kdi = tf.impedance_gains(fg, float(rng.uniform(2e-3, 6e-3)), float(rng.uniform(0.25, 0.4)))
    return tf.FingerController(fg, Kp, Kd, Kpi, Kdi, pretension=float(rng.uniform(50.0, 60.0)))


@check("singular_perturbation_holds", points=1)
def test_sp_public(student, rng):
    case = _sp_case(_stable_controller(rng))
    ok, info = _sp_verdict(case)
    # thresholds just either side of this loop's error and ratio: each condition alone decides one verdict
    _check_sp(student, case, min_ratio=0.5 * info["ratio"], max_error=1.25 * info["error"])   # holds
    _check_sp(student, case, min_ratio=0.5 * info["ratio"], max_error=0.8 * info["error"])    # error too large
    _check_sp(student, case)                                                                    # the chapter's


@check("singular_perturbation_holds", points=2, hidden=True)
def test_sp_hidden(student, rng):
    case = _sp_case(_stable_controller(rng))
    ok, info = _sp_verdict(case)
    _check_sp(student, case, min_ratio=1.25 * info["ratio"], max_error=2.0 * info["error"])   # scales too close
    # error and ratio pass, the delayed loop does not
    bad = _sp_case(_unstable_controller(rng))
    ok, info = _sp_verdict(bad)   # spectral radius > 1 over the whole drawn range (tests)
    _check_sp(student, bad, min_ratio=0.5 * info["ratio"], max_error=2.0 * info["error"])
    # the two tendons tuned to different bandwidths and an over-damped impedance: the fast poles and the reduced
    # poles each have different magnitudes, so "smallest" and "largest" in the ratio matter
    fg = tf.default_finger()
    w1, w2 = float(rng.uniform(850.0, 950.0)), float(rng.uniform(1000.0, 1100.0))
    (Kp1, Kd1), (Kp2, Kd2) = tf.force_gains_for_bandwidth(fg, w1), tf.force_gains_for_bandwidth(fg, w2)
    Kpi, Kdi = tf.impedance_gains(fg, float(rng.uniform(2e-3, 6e-3)), float(rng.uniform(1.5, 2.5)))
    mixed = tf.FingerController(fg, np.array([Kp1[0], Kp2[1]]), np.array([Kd1[0], Kd2[1]]), Kpi, Kdi,
                                pretension=float(rng.uniform(5.0, 30.0)))
    _check_sp(student, _sp_case(mixed))
    # the same gains at a soft and a stiff pretension, with the chapter's thresholds
    base = _controller(rng)
    for p in (8.0, 55.0):
        _check_sp(student, _sp_case(tf.FingerController(base.finger, base.Kp, base.Kd, base.Kp_imp, base.Kd_imp,
                                                        pretension=p)))


# ---------------------------------------------------------------------------------------------
# E. the cascaded condition (Schur complement)
# ---------------------------------------------------------------------------------------------

def _check_cascade(student, Kd, P, G):
    inputs = {"Kd_imp": Kd, "P": P, "G": G}
    got = student.call("cascade_condition", Kd, P, G)
    if not (isinstance(got, (tuple, list)) and len(got) == 2):
        fail("expected a pair (holds, margin)", what="cascade condition", inputs=inputs, function="cascade_condition")
    holds, margin = got
    ok, margins = tf.schur_condition(Kd, P, G)
    expect_close(margin, margins["schur"], rtol=1e-6, atol=1e-12,
                 what="margin: smallest eigenvalue of the Schur complement Kd_imp - P^T G^-1 P / 4",
                 inputs=inputs, function="cascade_condition",
                 hint="W = [[Kd_imp, P^T/2], [P/2, G]]; eliminate the G block.")
    if not isinstance(holds, (bool, np.bool_)):
        fail(f"expected holds to be True or False, got {type(holds).__name__}", what="cascade condition",
             inputs=inputs, function="cascade_condition")
    expect_close(float(bool(holds)), float(ok), what="verdict (1 = W is positive definite)", inputs=inputs,
                 function="cascade_condition")


def _finger_damping(rng):
    """The impedance damping of the kit's finger (1 x 1, N m s/rad) for a drawn stiffness and damping ratio."""
    return np.atleast_2d(tf.impedance_gains(tf.default_finger(), float(rng.uniform(2e-3, 6e-3)),
                                            float(rng.uniform(0.25, 0.4)))[1])


def _scaled_to_boundary(Kd, P, G, factor):
    """Scale G so the Schur margin sits on a chosen side of zero (factor > 1: holds)."""
    c = tf.cascade_G(Kd, P, factor=1.0)[0, 0]
    lam = np.linalg.eigvalsh(G).min()
    return G * (factor * c / lam)


@check("cascade_condition", points=1)
def test_cascade_public(student, rng):
    Kd, P, G = _cascade_inputs(rng, 1, 2)
    _check_cascade(student, Kd, P, G)
    _check_cascade(student, Kd, P, _scaled_to_boundary(Kd, P, np.eye(2), 0.8))


@check("cascade_condition", points=2, hidden=True)
def test_cascade_hidden(student, rng):
    for n, m in ((1, 2), (2, 3), (2, 3)):
        Kd, P, G = _cascade_inputs(rng, n, m)
        _check_cascade(student, Kd, P, G)
    Kd, P, G = _cascade_inputs(rng, 2, 3)
    _check_cascade(student, Kd, P, _scaled_to_boundary(Kd, P, np.eye(3), 1.3))
    _check_cascade(student, Kd, P, _scaled_to_boundary(Kd, P, np.eye(3), 0.7))
    # the real finger, on both sides of the boundary; then Kd_imp as a Python float
    Kd_f, P_f = _finger_damping(rng), tf.default_finger().P
    for factor in (1.3, 0.7):
        _check_cascade(student, Kd_f, P_f, _scaled_to_boundary(Kd_f, P_f, np.eye(2), factor))
    Kd, P, G = _cascade_inputs(rng, 1, 2)
    _check_cascade(student, float(Kd[0, 0]), P, G)


# ---------------------------------------------------------------------------------------------
# F. a G that satisfies it
# ---------------------------------------------------------------------------------------------

def _check_G(student, Kd, P):
    inputs = {"Kd_imp": Kd, "P": P}
    got = student.call("cascade_G", Kd, P)
    G = np.asarray(got, dtype=float) if got is not None else None
    m = P.shape[0]
    if G is None or G.shape != (m, m):
        fail(f"expected an {m} x {m} matrix (one row and column per tendon)", what="G", inputs=inputs,
             function="cascade_G")
    expect_true(bool(np.allclose(G, G.T, rtol=1e-9, atol=1e-12)), "G must be symmetric", what="G", inputs=inputs,
                function="cascade_G")
    eg = np.linalg.eigvalsh((G + G.T) / 2)
    expect_true(bool(eg.min() > 0), f"G must be positive definite (all eigenvalues > 0); yours has eigenvalues "
                f"{np.array2string(eg, precision=4)}", what="G", inputs=inputs, function="cascade_G")
    ok, margins = tf.schur_condition(Kd, P, G)
    scale = np.linalg.eigvalsh(np.atleast_2d(Kd)).min()
    expect_true(bool(ok and margins["schur"] > 1e-6 * scale),
                "with your G the Schur complement Kd_imp - P^T G^-1 P / 4 must be positive definite, with a margin "
                f"(not just on the boundary); with yours its smallest eigenvalue is {margins['schur']:.4g}",
                what="G", inputs=inputs, function="cascade_G")


def _aligned_G_inputs(rng):
    """Two joints, three tendons, P^T P strongest along Kd's weakest direction.

    The worst case for a G sized from the wrong eigenvalues (random draws only sometimes line the two up).
    """
    V, _ = np.linalg.qr(rng.normal(size=(2, 2)))
    Kd = V @ np.diag([1e-3, 1.0]) @ V.T
    U, _ = np.linalg.qr(rng.normal(size=(3, 2)))
    P = U @ np.diag(rng.uniform(3.0, 6.0) * np.array([1.0, 1.0 / rng.uniform(3.0, 10.0)])) @ V.T
    return Kd, P


@check("cascade_G", points=1)
def test_G_public(student, rng):
    Kd, P, _ = _cascade_inputs(rng, 1, 2)
    _check_G(student, Kd * 1e-3, P)   # a small damping needs a large G
    _check_G(student, *_aligned_G_inputs(rng))


@check("cascade_G", points=2, hidden=True)
def test_G_hidden(student, rng):
    for n, m in ((2, 3), (2, 4), (1, 2)):
        Kd, P, _ = _cascade_inputs(rng, n, m)
        # an elongated Kd: its smallest and largest eigenvalues differ a lot
        w, V = np.linalg.eigh(Kd)
        Kd = V @ np.diag(w * np.geomspace(1e-3, 1.0, n)) @ V.T
        _check_G(student, Kd, P * rng.uniform(2.0, 5.0))
    _check_G(student, *_aligned_G_inputs(rng))
    _check_G(student, _finger_damping(rng), tf.default_finger().P)
    Kd, P, _ = _cascade_inputs(rng, 1, 2)
    _check_G(student, float(Kd[0, 0]), P)
