"""Tendon-driven finger model, against independent results.

Independent means: finite differences of the nonlinear equations, numpy eigenvalues of matrices
assembled here from the scalar equations, root finding on the equilibrium equations, scipy
integration of the closed loops, and direct eigenvalue tests of the block matrices.
"""
import dataclasses

import numpy as np
import pytest
import scipy.integrate
import scipy.linalg
import scipy.optimize

from course.models import tendon_finger as tf
from course.models.flexible_joint import TABLE_12_1


@pytest.fixture(scope="module")
def finger():
    return tf.default_finger()


def _ctrl(finger, omega=1000.0, k_imp=4e-3, pretension=20.0, **kw):
    Kp, Kd = tf.force_gains_for_bandwidth(finger, omega)
    Kpi, Kdi = tf.impedance_gains(finger, k_imp)
    return tf.FingerController(finger, Kp, Kd, Kpi, Kdi, pretension=pretension, **kw)


# --- tendon law -------------------------------------------------------------------------------

def test_law_is_strictly_increasing_and_derivatives_match_finite_differences():
    law = tf.ExponentialTendon(k0=2000.0, s_c=2e-3)
    s = np.linspace(-2e-3, 6e-3, 201)
    f = law.force(s)
    assert np.all(np.diff(f) > 0)
    h = 1e-8
    fd_stiff = (law.force(s + h) - law.force(s - h)) / (2 * h)
    np.testing.assert_allclose(law.stiffness(s), fd_stiff, rtol=1e-6)
    fd_energy = (law.energy(s + h) - law.energy(s - h)) / (2 * h)
    np.testing.assert_allclose(fd_energy, f, rtol=1e-5, atol=1e-6)
    np.testing.assert_allclose(law.stretch(f), s, atol=1e-12)
    np.testing.assert_allclose(law.stiffness_at_force(f), law.stiffness(s), rtol=1e-9)


def test_law_rejects_bad_parameters_and_unreachable_forces():
    with pytest.raises(ValueError, match="k0 > 0"):
        tf.ExponentialTendon(k0=-1.0, s_c=1e-3)
    with pytest.raises(ValueError, match="forces above"):
        tf.ExponentialTendon(k0=1.0, s_c=1e-3).stretch(-1.0)


def test_joint_stiffness_at_nominal_pretension_is_table_12_1_by_finite_differences(finger):
    theta = finger.motor_positions_for_forces([20.0, 20.0], [0.0])
    h = 1e-7
    # restoring torque when the joint is nudged with the motors held
    tau = lambda q: float((finger.P.T @ finger.tendon_force(theta, [q]))[0])  # noqa: E731
    k_fd = -(tau(h) - tau(-h)) / (2 * h)
    assert k_fd == pytest.approx(TABLE_12_1["k"], rel=1e-6)
    for k in tf.PARAMETERS["stiffness_range"][0]:
        f0 = tf.pretension_for_joint_stiffness(finger, k)
        th = finger.motor_positions_for_forces([f0, f0], [0.0])
        tau_k = lambda q: float((finger.P.T @ finger.tendon_force(th, [q]))[0])  # noqa: E731
        assert -(tau_k(h) - tau_k(-h)) / (2 * h) == pytest.approx(k, rel=1e-6)


def test_rest_state_has_zero_acceleration(finger):
    ctrl = _ctrl(finger)
    x = ctrl.equilibrium()
    tau = ctrl.motor_torque_for_position(x, [0.0])
    thdd, qdd = finger.accelerations(x[:2], x[2:3], x[3:5], x[5:], tau)
    np.testing.assert_allclose(thdd, 0.0, atol=1e-9)
    np.testing.assert_allclose(qdd, 0.0, atol=1e-6)


# --- tendon forces from the pseudo-inverse ------------------------------------------------------

@pytest.mark.parametrize("seed", range(4))
def test_tendon_forces_reproduce_torque_and_keep_pulling(seed):
    rng = np.random.default_rng(seed)
    # three tendons on two joints with a positive null space: tendons 1, 2 flex, tendon 3 extends both
    P = np.array([[0.006, 0.0], [0.002, 0.005], [-0.008, -0.005]]) * rng.uniform(0.8, 1.2, (3, 1))
    h = tf.positive_null_vector(P)
    np.testing.assert_allclose(P.T @ h, 0.0, atol=1e-12)
    assert np.all(h >= 1 - 1e-12)
    for _ in range(10):
        tau = rng.normal(scale=0.2, size=2)
        f = tf.tendon_forces(tau, P, pretension=5.0, f_min=1.0)
        np.testing.assert_allclose(P.T @ f, tau, atol=1e-10)
        assert f.min() >= 1.0 - 1e-9
        # the part that is not pretension is the least-norm solution (orthogonal to the null space)
        f_p = np.linalg.lstsq(P.T, tau, rcond=None)[0]
        alpha = (f - f_p) @ h / (h @ h)
        np.testing.assert_allclose(f - f_p, alpha * h, atol=1e-10)
        assert alpha >= 5.0 - 1e-9


@pytest.mark.parametrize("seed", [0, 1, 16])
def test_positive_null_vector_is_the_null_direction_to_rounding(seed):
    # four tendons on three joints built around a known direction h whose two smallest entries nearly tie: the
    # linear programme (HiGHS, feasibility tolerance 1e-7) returned h wrong by 5e-5 for seeds 1 and 16, which
    # failed a correct lab 5 tendon_forces against the kit's reference
    rng = np.random.default_rng(seed)
    h = np.array([2.1, 1.0, 1.00002, 2.5])
    M = rng.normal(size=(3, 4)) * 5e-3
    M -= np.outer(M @ h, h) / (h @ h)         # rows orthogonal to h: P^T h = 0 with P = M^T
    np.testing.assert_allclose(tf.positive_null_vector(M.T), h, rtol=1e-12)


def test_tendon_forces_small_torque_keeps_the_pretension(finger):
    f = tf.tendon_forces([0.02], finger.P, 20.0)
    np.testing.assert_allclose(f, [22.0, 18.0])


def test_positive_null_vector_missing_raises():
    with pytest.raises(ValueError, match="positive null-space"):
        tf.positive_null_vector([[0.005], [0.005]])  # both tendons flex: none can oppose
    with pytest.raises(ValueError, match="joint torques"):
        tf.tendon_forces([1.0, 2.0], [[0.005], [-0.005]], 1.0)


# --- controllers ------------------------------------------------------------------------------

def test_force_law_term_by_term():
    rng = np.random.default_rng(3)
    th, thd, thdes, f, r, b = (rng.normal(size=2) for _ in range(6))
    Kp, Kd = 100.0, 2.0
    got = tf.force_control_torque(th, thd, thdes, f, r, Kp, Kd, b)
    np.testing.assert_allclose(got, r * f + r * Kp * (thdes - th) - r * Kd * thd + r * b)
    est = tf.friction_compensation(thd, r, 0.01, 0.02)
    np.testing.assert_allclose(r * est, 0.01 * thd + 0.02 * np.sign(thd))


def test_impedance_law_matches_eq_11_4():
    tau = tf.impedance_torque([0.1], [0.3], [0.2], 2.0, 0.5, q_dot_des=0.1, q_ddot_des=4.0, M=0.01,
                              coriolis=0.2, friction=0.05, gravity=-0.1)
    expected = 0.01 * 4.0 + 0.2 * 0.1 + 2.0 * 0.1 + 0.5 * (0.1 - 0.3) + 0.05 - 0.1
    np.testing.assert_allclose(tau, [expected])


def _static_force_without_feedforward(finger, Kp, f_des):
    """Equilibrium of the held-link force loop with PD only: r phi(r theta) = r Kp (theta_des - theta)."""
    r = finger.pulley[0]
    th_des = finger.tendon.stretch(f_des) / r
    th = scipy.optimize.brentq(lambda t: finger.tendon.force(r * t) - Kp * (th_des - t), -1.0, th_des)
    return float(finger.tendon.force(r * th))


@pytest.mark.parametrize("feedforward", [True, False])
def test_force_loop_settles_where_the_equilibrium_equation_says(finger, feedforward):
    Kp, Kd = tf.force_gains_for_bandwidth(finger, 60.0)
    ctrl = tf.FingerController(finger, Kp, Kd, feedforward=feedforward)
    out = tf.simulate(ctrl, 0.4, lambda t: np.array([30.0, 30.0]), mode="force", link_locked=True,
                      sample_time=None)
    expected = 30.0 if feedforward else _static_force_without_feedforward(finger, Kp[0], 30.0)
    assert out.force[-1, 0] == pytest.approx(expected, rel=2e-3)
    if not feedforward:
        assert expected < 29.5  # the PD alone leaves a visible error at this soft tuning


def test_force_lyapunov_decreases_along_the_held_link_loop(finger):
    Kp, Kd = tf.force_gains_for_bandwidth(finger, 100.0)
    ctrl = tf.FingerController(finger, Kp, Kd, relative_damping=False)
    f_des = np.array([35.0, 25.0])
    out = tf.simulate(ctrl, 0.15, lambda t: f_des, mode="force", link_locked=True, sample_time=None)
    th_des = finger.motor_positions_for_forces(f_des, [0.0])
    V = np.array([tf.force_lyapunov(finger, a, b, th_des, Kp) for a, b in zip(out.theta, out.theta_dot)])
    assert V[0] > 0 and V[-1] < 1e-3 * V[0]
    assert np.all(np.diff(V) <= 1e-9 * V[0])
    # V' = -theta'^T E Kd theta' (eq. 11.8 with exact friction compensation), by finite differences
    dV = np.gradient(V, out.t)
    pred = -np.einsum("ij,ij->i", out.theta_dot, finger.pulley * Kd * out.theta_dot)
    k = slice(5, len(V) - 5)
    np.testing.assert_allclose(dV[k], pred[k], atol=2e-2 * np.abs(pred).max())


def test_impedance_lyapunov_decreases_with_ideal_torque_source():
    M, Kp, Kd = 4e-7, 4e-3, 2.4e-5

    def rhs(t, z):
        tau = tf.impedance_torque([z[0]], [z[1]], [0.0], Kp, Kd)
        return [z[1], tau[0] / M]
    sol = scipy.integrate.solve_ivp(rhs, (0, 0.2), [0.3, 0.0], rtol=1e-10, atol=1e-12, max_step=1e-4)
    V = np.array([tf.impedance_lyapunov([[M]], Kp, [a], [b]) for a, b in sol.y.T])
    assert np.all(np.diff(V) <= 1e-12) and V[-1] < 1e-3 * V[0]


# --- linearisation and time scales --------------------------------------------------------------

def _closed_loop_rhs(ctrl):
    fg = ctrl.finger

    def f(x):
        tau = ctrl.motor_torque_for_position(x, [0.0])
        thdd, qdd = fg.accelerations(x[:2], x[2:3], x[3:5], x[5:], tau)
        return np.concatenate([x[3:], thdd, qdd])
    return f


@pytest.mark.parametrize("flags", [dict(), dict(feedforward=False), dict(friction_compensation=False),
                                   dict(relative_damping=False)])
def test_linearisation_matches_finite_differences(finger, flags):
    ctrl = _ctrl(finger, omega=300.0, **flags)
    A = tf.closed_loop_matrix(ctrl)
    f, x0 = _closed_loop_rhs(ctrl), ctrl.equilibrium()
    J = np.empty_like(A)
    scale = np.array([1e-6] * 3 + [1e-5] * 3)
    for i in range(6):
        dx = np.zeros(6)
        dx[i] = scale[i]
        J[:, i] = (f(x0 + dx) - f(x0 - dx)) / (2 * scale[i])
    np.testing.assert_allclose(A, J, rtol=1e-4, atol=1e-6 * np.abs(A).max())


def _fourth_order_differential_mode(finger, ctrl):
    """Differential mode of the symmetric pair, from the scalar equations (independent of the model code).

    With theta_1 = c + d, theta_2 = c - d and both pulleys r, the joint only sees d:
    B d'' = -r k (r d - r q) + r (F tau) + r Kp (r^-1 (F tau / k + r q) - d) - r Kd (d' - q')
    M q'' = 2 r k (r d - r q) - D_q q',   F tau = -(Kpi q + Kdi q') / (2 r)
    """
    r, B, M = finger.pulley[0], finger.motor_inertia[0], finger.link_inertia[0, 0]
    k = float(finger.tendon.stiffness_at_force(ctrl.pretension))
    Kp, Kd, Kpi, Kdi, Dq = ctrl.Kp[0], ctrl.Kd[0], ctrl.Kp_imp, ctrl.Kd_imp, finger.link_viscous[0]
    # f_des differential part per tendon: -(Kpi q + Kdi q') / (2 r)
    a_fq, a_fqd = -Kpi / (2 * r), -Kdi / (2 * r)
    d_d = (-r * k * r - r * Kp) / B
    d_q = (r * k * r + r * a_fq + Kp * (a_fq / k + r)) / B
    d_dd = -r * Kd / B
    d_qd = (r * a_fqd + Kp * a_fqd / k + r * Kd) / B
    q_d, q_q, q_qd = 2 * r * k * r / M, -2 * r * k * r / M, -Dq / M
    return np.array([[0, 0, 1, 0], [0, 0, 0, 1], [d_d, d_q, d_dd, d_qd], [q_d, q_q, 0, q_qd]])


@pytest.mark.parametrize("pretension", [13.0, 20.0, 42.0])
def test_closed_loop_poles_are_common_mode_plus_fourth_order_model(finger, pretension):
    ctrl = _ctrl(finger, pretension=pretension)
    full = np.sort_complex(np.linalg.eigvals(tf.closed_loop_matrix(ctrl)))
    r, B = finger.pulley[0], finger.motor_inertia[0]
    k = float(finger.tendon.stiffness_at_force(pretension))
    common = np.roots([B, r * ctrl.Kd[0], r * (r * k + ctrl.Kp[0])])
    diff = np.linalg.eigvals(_fourth_order_differential_mode(finger, ctrl))
    expected = np.sort_complex(np.concatenate([common, diff]))
    np.testing.assert_allclose(full, expected, rtol=1e-8)


@pytest.mark.parametrize("pretension", [5.0, 13.0, 42.0, 60.0])
def test_time_scale_ratio_matches_the_oscillator_frequencies(finger, pretension):
    ctrl = _ctrl(finger, omega=600.0, k_imp=1e-3, pretension=pretension)
    r, B, M = finger.pulley[0], finger.motor_inertia[0], finger.link_inertia[0, 0]
    k = float(finger.tendon.stiffness_at_force(pretension))
    # both subsystems are underdamped: |pole| is the natural frequency
    w_force = np.sqrt(r * (r * k + ctrl.Kp[0]) / B)
    w_link = np.sqrt(ctrl.Kp_imp / M)
    assert tf.time_scale_ratio(ctrl) == pytest.approx(w_force / w_link, rel=1e-9)


def test_boundary_layer_poles_are_the_full_loop_with_a_frozen_link(finger):
    ctrl = _ctrl(finger, omega=300.0)
    heavy = dataclasses.replace(finger, link_inertia=np.array([[1e9]]))
    full = np.linalg.eigvals(tf.closed_loop_matrix(dataclasses.replace(ctrl, finger=heavy)))
    for p in tf.boundary_layer_poles(ctrl):
        assert np.abs(full - p).min() < 1e-6 * abs(p)


def _error_from_fourth_order(finger, ctrl):
    ev = np.linalg.eigvals(_fourth_order_differential_mode(finger, ctrl))
    slow = ev[np.argsort(np.abs(ev))][:2]
    red = np.roots([finger.link_inertia[0, 0], ctrl.Kd_imp + finger.link_viscous[0], ctrl.Kp_imp])
    return max(np.abs(slow - p).min() / abs(p) for p in red)


def test_slow_pole_error_grows_with_pretension_and_matches_fourth_order_model(finger):
    errors = []
    for f0 in (5.0, 13.0, 20.0, 42.0, 60.0):
        ctrl = _ctrl(finger, pretension=f0)
        e = tf.slow_pole_error(ctrl)
        assert e == pytest.approx(_error_from_fourth_order(finger, ctrl), rel=1e-9)
        errors.append(e)
    assert np.all(np.diff(errors) > 0)


def test_slow_pole_error_vanishes_as_force_loop_gets_faster(finger):
    errors = [tf.slow_pole_error(_ctrl(finger, omega=w, k_imp=1e-3, pretension=5.0)) for w in (300, 1e3, 3e3, 1e4, 3e4)]
    assert np.all(np.diff(errors) < 0) and errors[-1] < 0.05
    # a 30 000 rad/s force loop separates the scales, but only a much faster sampler than the finger's runs it
    ok, info = tf.singular_perturbation_holds(_ctrl(finger, omega=3e4, k_imp=1e-3, pretension=5.0), sample_time=1e-6)
    assert ok and info["ratio"] > 5 and info["spectral_radius"] < 1
    assert not tf.singular_perturbation_holds(_ctrl(finger, omega=300.0, pretension=42.0))[0]


def test_singular_perturbation_needs_the_delayed_loop_stable(finger):
    # separated scales and a small slow-pole error do not help when the sampled loop with its delay is unstable
    ctrl = _ctrl(finger, omega=3e4, k_imp=1e-3, pretension=5.0)
    ok, info = tf.singular_perturbation_holds(ctrl)
    assert info["ratio"] > tf.SP_MIN_RATIO and info["error"] < tf.SP_MAX_ERROR
    assert info["spectral_radius"] > 1 and not ok


def test_singular_perturbation_test_is_the_controller_verdict(finger):
    # the array-level definition (lab 5 part D) and the controller-level one give the same verdict and numbers
    for omega, p in ((1000.0, 20.0), (1300.0, 41.8), (1200.0, 5.0)):
        ctrl = _ctrl(finger, omega=omega, k_imp=4e-3, pretension=p)
        ok, info = tf.singular_perturbation_holds(ctrl)
        ok2, info2 = tf.singular_perturbation_test(
            tf.closed_loop_matrix(ctrl), tf.boundary_layer_poles(ctrl), finger.link_inertia[0, 0], ctrl.Kp_imp,
            ctrl.Kd_imp, finger.link_viscous[0], tf.sampled_spectral_radius(ctrl))
        assert ok == ok2
        assert info2["error"] == pytest.approx(tf.slow_pole_error(ctrl), rel=1e-12)
        assert info2["ratio"] == pytest.approx(tf.time_scale_ratio(ctrl), rel=1e-12)
        assert info == pytest.approx(info2, rel=1e-12)


def test_nominal_chapter_controller_fails_its_own_test(finger):
    # issue 16 item 2: the chapter's 1000 rad/s loop at 20 N misses the 0.2 tolerance; 1300 rad/s at the stiff
    # end of the thesis range is unstable with the 333 us delay (lab 5's seeded range reached it)
    ok, info = tf.singular_perturbation_holds(_ctrl(finger, omega=1000.0, k_imp=4e-3, pretension=20.0))
    assert not ok and info["error"] == pytest.approx(0.419, abs=5e-4) and info["ratio"] >= tf.SP_MIN_RATIO
    ok, info = tf.singular_perturbation_holds(_ctrl(finger, omega=1300.0, k_imp=4e-3, pretension=41.8))
    assert not ok and info["spectral_radius"] == pytest.approx(1.026, abs=5e-4)


def test_link_damping_note_is_computed():
    # issue 16 item 4: Table 12.1's d_q on this link is zeta 1.22 on the spring and 15 on a 4e-3 impedance
    note = tf.PARAMETERS["link_viscous"][2]
    assert tf.link_damping_ratio(1.2e-3, 0.605) == pytest.approx(1.2197, abs=1e-4)
    assert tf.link_damping_ratio(1.2e-3, 4e-3) == pytest.approx(15.0, rel=1e-9)
    assert "1.22" in note and " 15 " in note and "60 times" not in note


# --- cascade: Schur complement -------------------------------------------------------------------

@pytest.mark.parametrize("seed", range(20))
def test_schur_condition_agrees_with_eigenvalues_of_W(seed):
    rng = np.random.default_rng(seed)
    n, m = rng.integers(1, 3), rng.integers(2, 4)
    A = rng.normal(size=(n, n))
    Kd = A @ A.T + rng.uniform(0.01, 1) * np.eye(n)
    P = rng.normal(size=(m, n))
    C = rng.normal(size=(m, m))
    G = C @ C.T + rng.uniform(0.01, 2) * np.eye(m)
    ok, margins = tf.schur_condition(Kd, P, G)
    W = tf.cascade_W(Kd, P, G)
    assert W.shape == (n + m, n + m)
    assert ok == bool(np.linalg.eigvalsh(W).min() > 0)
    # the printed W (with -G) is never positive definite: its lower block is negative definite
    assert np.linalg.eigvalsh(tf.printed_W(Kd, P, G)).max() > 0 > np.linalg.eigvalsh(tf.printed_W(Kd, P, G)).min()
    Gs = tf.cascade_G(Kd, P)
    assert tf.schur_condition(Kd, P, Gs)[0] and np.linalg.eigvalsh(tf.cascade_W(Kd, P, Gs)).min() > 0
    # factor 1 is the boundary: the smallest eigenvalue of the Schur complement is zero
    assert tf.schur_condition(Kd, P, tf.cascade_G(Kd, P, factor=1.0))[1]["schur"] == pytest.approx(0.0, abs=1e-9)
    assert not tf.schur_condition(Kd, P, tf.cascade_G(Kd, P, factor=0.9))[0]


def test_cascade_lyapunov_derivative_is_minus_wWw_and_decreases():
    rng = np.random.default_rng(7)
    P = np.array([[0.005], [-0.005]])
    M, Kpi, Kdi = 4e-7, 4e-3, 2.4e-5
    Bf, Kpf, Kdf = 1.0, 4e4, 300.0
    lyap = tf.cascade_lyapunov(M, Kpi, Kdi, P, Bf, Kpf, Kdf)
    A = tf.cascade_system(M, Kpi, Kdi, P, Bf, Kpf, Kdf)
    X = lyap.X
    for _ in range(5):
        z = rng.normal(size=6)
        w = np.concatenate([z[1:2], z[2:4], z[4:6]])
        lhs = z @ (A.T @ X + X @ A) @ z
        assert lhs == pytest.approx(-w @ lyap.W_full @ w, rel=1e-8, abs=1e-12)
    assert lyap.holds and np.linalg.eigvalsh(lyap.W_full).min() > 0
    ts = np.linspace(0, 0.1, 400)
    z0 = np.array([0.2, 0.0, 1.0, -0.5, 0.0, 0.0])
    V = [lyap.V(scipy.linalg.expm(A * t) @ z0) for t in ts]
    assert np.all(np.diff(V) <= 1e-12 * V[0]) and V[-1] < V[0]


# --- simulation and frequency response ------------------------------------------------------------

def test_sampled_delayed_loop_tracks_continuous_loop(finger):
    ctrl = _ctrl(finger)
    ref = lambda t: np.array([0.2 if t > 0.005 else 0.0])  # noqa: E731
    a = tf.simulate(ctrl, 0.08, ref)
    b = tf.simulate(ctrl, 0.08, ref, sample_time=None)
    assert a.q[-1, 0] == pytest.approx(b.q[-1, 0], rel=2e-2)
    assert a.q[-1, 0] > 0.5 * 0.2  # well on its way to the target
    # the delay shifts the response: the first motion comes one sample later
    moved = lambda out: out.t[np.argmax(np.abs(out.theta[:, 0] - out.theta[0, 0]) > 1e-6)]  # noqa: E731
    assert moved(a) > moved(b)


def _simulate_with_solve_ivp(ctrl, t_final, reference, link_locked, delay_samples=1):
    """The sampled, delayed loop integrated sample by sample with scipy's solve_ivp (RK45), the first step the
    whole sample: the independent method behind simulate's own stepper."""
    fg, T = ctrl.finger, tf.CONTROL_DELAY
    m, n = fg.m, fg.n
    law = ctrl.motor_torque_for_forces if link_locked else ctrl.motor_torque_for_position
    x = ctrl.equilibrium()
    pending, xs = [law(x, reference(0.0))] * delay_samples, [x]
    ts = np.arange(int(round(t_final / T)) + 1) * T
    for k in range(ts.size - 1):
        pending.append(law(x, reference(ts[k])))
        tau = pending.pop(0)

        def rhs(t, z):
            thdd, qdd = fg.accelerations(z[:m], z[m:m + n], z[m + n:2 * m + n], z[2 * m + n:], tau)
            if link_locked:
                return np.concatenate([z[m + n:2 * m + n], np.zeros(n), thdd, np.zeros(n)])
            return np.concatenate([z[m + n:], thdd, qdd])
        x = scipy.integrate.solve_ivp(rhs, (ts[k], ts[k + 1]), x, rtol=1e-6, atol=1e-9,
                                      first_step=ts[k + 1] - ts[k]).y[:, -1]
        xs.append(x)
    return np.array(xs)


@pytest.mark.parametrize("link_locked, delay", [(True, 1), (False, 1), (False, 2)])
def test_sampled_simulation_steps_as_solve_ivp_does(finger, link_locked, delay):
    ctrl = _ctrl(finger, omega=60.0 if link_locked else 1000.0)
    ref = ((lambda t: np.array([20.0, 20.0]) + (12.0 if t >= 1e-3 else 0.0)) if link_locked
           else (lambda t: np.array([0.2 if t >= 1e-3 else 0.0])))
    out = tf.simulate(ctrl, 0.01, ref, mode="force" if link_locked else "position", link_locked=link_locked,
                      delay_samples=delay)
    expected = _simulate_with_solve_ivp(ctrl, 0.01, ref, link_locked, delay)
    assert out.x.shape == expected.shape
    # the same steps, so the same numbers up to rounding (each state column relative to its own size)
    scale = np.abs(expected).max(axis=0) + 1e-300
    assert np.abs(out.x - expected).max(axis=0) / scale == pytest.approx(0.0, abs=1e-11)
    assert np.ptp(out.x[:, 0]) > 1e-4       # the step moved the motors


@pytest.mark.parametrize("delay", [1, 2])
def test_sampled_simulation_with_a_law_that_refills_one_array(finger, delay):
    # a law may return the same array every sample: the delayed torques and the stepper's memory of the held
    # torque must be copies, or the run silently loses its delay or starts a sample from a stale derivative
    ctrl = _ctrl(finger, omega=60.0)
    ref = lambda t: np.array([20.0, 20.0]) + (12.0 if t >= 1e-3 else 0.0)   # noqa: E731
    buffer = np.zeros(2)

    def refilling(x, f_des):
        buffer[:] = ctrl.motor_torque_for_forces(x, f_des)
        return buffer
    options = dict(mode="force", link_locked=True, delay_samples=delay)
    fresh = tf.simulate(ctrl, 0.01, ref, law=ctrl.motor_torque_for_forces, **options)
    refilled = tf.simulate(ctrl, 0.01, ref, law=refilling, **options)
    np.testing.assert_array_equal(refilled.x, fresh.x)
    np.testing.assert_array_equal(refilled.u, fresh.u)
    assert np.ptp(fresh.x[:, 0]) > 1e-4


def test_sampled_simulation_fails_loudly_when_it_diverges(finger):
    ctrl = _ctrl(finger)
    x0 = ctrl.equilibrium() + np.array([0.0, 0.0, 1.0, 0.0, 0.0, 0.0])   # joint far off the motors: huge stretch
    with pytest.raises((FloatingPointError, RuntimeError)), np.errstate(all="ignore"):
        tf.simulate(ctrl, 0.01, lambda t: np.array([0.0]), x0=x0, delay_samples=2)


def test_frequency_response_is_one_at_dc_and_matches_a_simulated_sine(finger):
    ctrl = _ctrl(finger)
    assert abs(tf.frequency_response(ctrl, [1e-6])[0]) == pytest.approx(1.0, rel=1e-4)
    w = 60.0
    gain_sim = tf.sine_gain(ctrl, w, periods=6, sample_time=None)
    assert gain_sim == pytest.approx(abs(tf.frequency_response(ctrl, [w])[0]), rel=2e-2)


# --- sampled loop with delay ---------------------------------------------------------------------

def test_sampled_radius_without_delay_tends_to_continuous_poles(finger):
    ctrl = _ctrl(finger, omega=300.0)
    Ts = 1e-6
    rate = np.linalg.eigvals(tf.closed_loop_matrix(ctrl)).real.max()
    assert tf.sampled_spectral_radius(ctrl, Ts, 0) == pytest.approx(np.exp(rate * Ts), abs=1e-8)


@pytest.mark.parametrize("omega, grows", [(1200.0, False), (1700.0, True)])
def test_delay_limit_agrees_with_nonlinear_simulation(finger, omega, grows):
    limit = tf.fastest_stable_force_loop(finger)
    assert (omega > limit) == grows
    ctrl = _ctrl(finger, omega=omega)
    x0 = ctrl.equilibrium()
    x0[0] += 1e-4  # small motor offset: stays in the linear range while it decays or grows
    out = tf.simulate(ctrl, 0.03, lambda t: np.array([0.0]), x0=x0)
    dev = np.abs(out.x - ctrl.equilibrium()).max(axis=1)
    third = len(dev) // 3
    assert (dev[-third:].max() > dev[:third].max()) == grows


def test_designed_link_damping_includes_the_joint_friction(finger):
    # issue 16 item 8: impedance_gains sizes the gain for zeta; the reduced model adds D_q, so the link the
    # chapter designs has zeta = 0.55 for the 4e-3 Nm/rad impedance, not 0.3
    ctrl = _ctrl(finger, omega=1000.0, k_imp=4e-3)
    p = tf.reduced_poles(ctrl)[0]
    assert -p.real / abs(p) == pytest.approx(0.55, abs=1e-9)
    assert ctrl.Kd_imp / (2 * np.sqrt(ctrl.Kp_imp * finger.link_inertia[0, 0])) == pytest.approx(0.3)
