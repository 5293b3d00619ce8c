"""The two-link arm model against an independent sympy Lagrangian derivation and finite differences."""
import math

import numpy as np
import pytest
import sympy as sp

from course.models.two_link_arm import (TwoLinkArm, computed_torque, forward_dynamics, forward_kinematics,
                                        elbow_position, pd_linearised_poles, inverse_kinematics, jacobian, mass_matrix,
                                        velocity_terms, wrap_angle)

ARMS = [TwoLinkArm(0.5, 0.5, 0.2, 0.2), TwoLinkArm(0.7, 0.3, 1.5, 0.4, 0.01, 0.002)]


def _lagrangian_reference(arm):
    """M(q) and V(q, qd) derived by sympy from the kinetic energy of the two masses."""
    q1, q2, w1, w2 = sp.symbols("q1 q2 w1 w2")
    t = sp.symbols("t")
    th1, th2 = sp.Function("th1")(t), sp.Function("th2")(t)
    p1 = sp.Matrix([arm.l1 * sp.cos(th1), arm.l1 * sp.sin(th1)])
    p2 = p1 + sp.Matrix([arm.l2 * sp.cos(th1 + th2), arm.l2 * sp.sin(th1 + th2)])
    v1, v2 = p1.diff(t), p2.diff(t)
    kinetic = (arm.m1 * v1.dot(v1) + arm.m2 * v2.dot(v2)) / 2 \
        + arm.i1 * th1.diff(t) ** 2 / 2 + arm.i2 * (th1.diff(t) + th2.diff(t)) ** 2 / 2
    eqs = [sp.diff(kinetic.diff(th.diff(t)), t) - kinetic.diff(th) for th in (th1, th2)]
    subs = {th1.diff(t, 2): sp.Symbol("a1"), th2.diff(t, 2): sp.Symbol("a2")}
    subs2 = {th1.diff(t): w1, th2.diff(t): w2}
    subs3 = {th1: q1, th2: q2}
    eqs = [sp.expand(e.subs(subs).subs(subs2).subs(subs3)) for e in eqs]
    a = sp.symbols("a1 a2")
    M = sp.Matrix([[e.diff(ai) for ai in a] for e in eqs])
    V = sp.Matrix([e.subs({a[0]: 0, a[1]: 0}) for e in eqs])
    return sp.lambdify((q1, q2), M, "numpy"), sp.lambdify((q1, q2, w1, w2), V, "numpy")


@pytest.mark.parametrize("arm", ARMS)
def test_dynamics_match_sympy_lagrangian(arm):
    M_ref, V_ref = _lagrangian_reference(arm)
    rng = np.random.default_rng(3)
    for _ in range(20):
        q, qd = rng.uniform(-math.pi, math.pi, 2), rng.uniform(-5, 5, 2)
        np.testing.assert_allclose(mass_matrix(arm, q), np.array(M_ref(*q), dtype=float), atol=1e-12)
        np.testing.assert_allclose(velocity_terms(arm, q, qd), np.array(V_ref(*q, *qd), dtype=float).ravel(),
                                   atol=1e-12)


@pytest.mark.parametrize("arm", ARMS)
def test_mass_matrix_symmetric_positive_definite(arm):
    for q2 in np.linspace(-math.pi, math.pi, 13):
        M = mass_matrix(arm, [0.3, q2])
        np.testing.assert_allclose(M, M.T)
        assert np.all(np.linalg.eigvalsh(M) > 0)


@pytest.mark.parametrize("arm", ARMS)
def test_jacobian_matches_finite_differences(arm):
    q, h = np.array([0.4, -1.1]), 1e-6
    numeric = np.column_stack([(forward_kinematics(arm, q + h * e) - forward_kinematics(arm, q - h * e)) / (2 * h)
                               for e in np.eye(2)])
    np.testing.assert_allclose(jacobian(arm, q), numeric, atol=1e-8)


@pytest.mark.parametrize("elbow", ["down", "up"])
def test_inverse_kinematics_round_trip_and_elbow_sign(elbow):
    arm = ARMS[1]
    rng = np.random.default_rng(5)
    for _ in range(50):
        r = rng.uniform(abs(arm.l1 - arm.l2) + 0.01, arm.l1 + arm.l2 - 0.01)
        a = rng.uniform(-math.pi, math.pi)
        x, y = r * math.cos(a), r * math.sin(a)
        q = inverse_kinematics(arm, x, y, elbow)
        np.testing.assert_allclose(forward_kinematics(arm, q), [x, y], atol=1e-9)
        assert (q[1] >= 0) if elbow == "down" else (q[1] <= 0)
        # "down": the elbow is clockwise of the shoulder-hand line (negative cross product)
        e = elbow_position(arm, q)
        cross = x * e[1] - y * e[0]
        assert (cross <= 1e-12) if elbow == "down" else (cross >= -1e-12)


def test_inverse_kinematics_rejects_unreachable_points():
    with pytest.raises(ValueError, match="outside the reach"):
        inverse_kinematics(ARMS[0], 1.2, 0.0)
    with pytest.raises(ValueError, match="elbow"):
        inverse_kinematics(ARMS[0], 0.5, 0.0, elbow="sideways")


@pytest.mark.parametrize("arm", ARMS)
def test_computed_torque_linearises_and_decouples(arm):
    rng = np.random.default_rng(11)
    for _ in range(10):
        q, qd, acc = rng.normal(size=2), rng.normal(size=2), rng.normal(size=2)
        np.testing.assert_allclose(forward_dynamics(arm, q, qd, computed_torque(arm, q, qd, acc)), acc,
                                   atol=1e-10)


def test_hand_force_enters_through_the_jacobian_transpose():
    arm, q, f = ARMS[0], np.array([0.3, 0.9]), np.array([2.0, -1.0])
    with_force = forward_dynamics(arm, q, [0, 0], [0, 0], hand_force=f)
    np.testing.assert_allclose(mass_matrix(arm, q) @ with_force, -jacobian(arm, q).T @ f, atol=1e-12)


def test_wrap_angle():
    assert wrap_angle(math.pi + 0.1) == pytest.approx(-math.pi + 0.1)
    np.testing.assert_allclose(wrap_angle(np.array([0.0, 2 * math.pi, -3 * math.pi / 2])),
                               [0.0, 0.0, math.pi / 2], atol=1e-12)


def _fd_closed_loop_poles(arm, q, kp, kd, h=1e-6):
    """Poles of PD on the arm from a finite-difference linearisation of the nonlinear closed loop."""
    def field(x):
        tau = kp * (q - x[:2]) - kd * x[2:]
        return np.r_[x[2:], forward_dynamics(arm, x[:2], x[2:], tau)]
    x0 = np.r_[q, 0.0, 0.0]
    a = np.column_stack([(field(x0 + h * e) - field(x0 - h * e)) / (2 * h) for e in np.eye(4)])
    return np.linalg.eigvals(a)


@pytest.mark.parametrize("arm", ARMS)
def test_pd_linearised_poles_match_a_finite_difference_linearisation(arm):
    kp, kd = np.array([3.0, 1.2]), np.array([0.4, 0.1])
    for q2 in (0.3, 1.5, 2.4):
        q = np.array([0.2, q2])
        got = pd_linearised_poles(arm, q, kp, kd)
        ref = _fd_closed_loop_poles(arm, q, kp, kd)
        for p in ref:
            assert np.min(np.abs(got - p)) < 1e-5 * max(1.0, abs(p))
        assert np.all(got[:-1].real >= got[1:].real - 1e-12)       # slowest decay first


def test_chapter_12_pd_damping_at_two_poses():
    """Chapter 12's numbers: PD tuned (zeta 0.7, 8 rad/s, diagonal inertias) at q2 = 2.4, run at q2 = 2.4 and 0.3."""
    arm = TwoLinkArm(0.5, 0.5, 0.2, 0.2)
    m = np.diag(mass_matrix(arm, [0.0, 2.4]))
    kp, kd = m * 64.0, m * 2 * 0.7 * 8.0
    least = {}
    for q2 in (2.4, 0.3):
        ref = _fd_closed_loop_poles(arm, np.array([0.0, q2]), kp, kd)
        got = pd_linearised_poles(arm, [0.0, q2], kp, kd)
        z_ref, z_got = np.min(-ref.real / np.abs(ref)), np.min(-got.real / np.abs(got))
        assert z_got == pytest.approx(z_ref, abs=1e-6)
        least[q2] = z_got
    assert least[0.3] < least[2.4] < 0.7          # coupling already costs damping; the stretched arm rings more


def _nonlinear_step(arm, q0, step, torque, seconds=1.5):
    """Joint changes / step of the full nonlinear arm under ``torque(q, qd, ref)``, integrated by solve_ivp."""
    from scipy.integrate import solve_ivp
    ref = q0 + step
    t = np.linspace(0.0, seconds, 1501)
    sol = solve_ivp(lambda _, x: np.r_[x[2:], forward_dynamics(arm, x[:2], x[2:], torque(x[:2], x[2:], ref))],
                    (0.0, seconds), np.r_[q0, 0.0, 0.0], t_eval=t, method="DOP853", rtol=1e-8, atol=1e-10)
    return t, (sol.y[:2].T - q0) / step


def test_chapter_12_pd_overshoot_depends_on_the_pose_and_computed_torque_does_not():
    """Chapter 12's numbers, without pymunk: shoulder overshoot of PD (about 2.3 % and 13.9 %) and of computed torque
    (4.60 % = 100 exp(-pi 0.7 / sqrt(1 - 0.49)) at both poses) for a 0.1 rad step."""
    from course.models.direct_drive import step_metrics
    arm = TwoLinkArm(0.5, 0.5, 0.2, 0.2)
    m = np.diag(mass_matrix(arm, [0.0, 2.4]))
    kp, kd = m * 64.0, m * 2 * 0.7 * 8.0
    step = np.array([0.1, -0.1])
    pd = {}
    for q2 in (2.4, 0.3):
        q0 = np.array([0.0, q2])
        t, y = _nonlinear_step(arm, q0, step, lambda q, qd, ref: kp * (ref - q) - kd * qd)
        pd[q2] = step_metrics(t, y[:, 0], final_value=1.0).overshoot
        t, y = _nonlinear_step(arm, q0, step, lambda q, qd, ref: computed_torque(arm, q, qd, 64.0 * (ref - q) - 11.2 * qd))
        for j in (0, 1):
            assert step_metrics(t, y[:, j], final_value=1.0).overshoot == pytest.approx(
                100 * math.exp(-math.pi * 0.7 / math.sqrt(1 - 0.49)), abs=0.01)
    assert pd[2.4] == pytest.approx(2.3, abs=0.5)
    assert pd[0.3] == pytest.approx(13.9, abs=0.5)
