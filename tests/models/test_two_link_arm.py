"""The two-link arm model against an independent sympy Lagrangian derivation and finite differences."""
import math

import numpy as np
import pytest
import sympy as sp

from course.models.two_link_arm import (TwoLinkArm, computed_torque, forward_dynamics, forward_kinematics,
                                        elbow_position, inverse_kinematics, jacobian, mass_matrix,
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
