"""course.models.observer against independent methods: python-control's obsv/place/acker/lqe, an ODE solver,
the estimate error measured on a simulation, and the eigenvalues of the two halves of the separated loop."""
import control as ct
import numpy as np
import pytest
import scipy.integrate

from course.models import observer as ob
from course.models.flexible_joint import TABLE_13_1_Q, TABLE_13_1_R, FlexibleJoint

JOINT = FlexibleJoint.table_12_1()
A, B, C = JOINT.A, JOINT.B, ob.MOTOR_ANGLE
#: Observer poles of chapter 11's example (1/s): real, distinct, faster than the LQR's.
POLES = np.array([-400.0, -500.0, -600.0, -700.0])


def _moderate(rng):
    return FlexibleJoint(m=rng.uniform(0.2, 1.0), b=rng.uniform(0.05, 0.5), k=rng.uniform(10, 60),
                         d_q=rng.uniform(0.05, 0.5), d_theta=rng.uniform(0.05, 0.5))


def test_observability_matrix_is_pythoncontrols_obsv():
    for plant in (JOINT, _moderate(np.random.default_rng(1))):
        assert np.allclose(ob.observability_matrix(plant.A, C), ct.obsv(plant.A, C), rtol=1e-12, atol=0)


def test_rank_motor_angle_yes_speeds_no():
    assert ob.observability_rank(A, C) == 4
    assert ob.observability_rank(A, [[0, 0, 0, 1.0]]) == 3      # motor speed only: the rigid angle is invisible
    assert ob.observability_rank(A, [[0, 1.0, 0, 0]]) == 3      # link speed only: the same
    # python-control's matrix_rank on the unscaled matrix agrees for the motor angle of a moderate joint
    plant = _moderate(np.random.default_rng(2))
    assert np.linalg.matrix_rank(ct.obsv(plant.A, C)) == ob.observability_rank(plant.A, C) == 4


def test_nearly_unobservable_joint_is_still_full_rank_and_placeable():
    soft = FlexibleJoint(m=0.5, b=0.2, k=1e-4, d_q=0.1, d_theta=0.1)      # the link hardly pulls on the motor
    assert ob.observability_rank(soft.A, C) == 4
    L = ob.ackermann_observer_gain(soft.A, C, [-2.0, -3.0, -4.0, -5.0])
    assert np.allclose(L, np.ravel(ct.acker(soft.A.T, C.T, [-2.0, -3.0, -4.0, -5.0])), rtol=1e-6)
    assert np.abs(L).max() > 1e4                                   # the price of seeing the link through a weak spring


def test_ackermann_gain_matches_place_on_the_dual_for_table_12_1():
    L = ob.ackermann_observer_gain(A, C, POLES)
    L_place = np.ravel(ct.place(A.T, C.T, POLES))
    assert np.allclose(L, L_place, rtol=1e-6, atol=0)
    assert np.allclose(ob.observer_poles(A, C, L), np.sort(POLES), rtol=1e-6)


def test_ackermann_gain_for_complex_and_repeated_poles():
    rng = np.random.default_rng(3)
    plant = _moderate(rng)
    for poles in ([-3 + 4j, -3 - 4j, -8.0, -8.0], [-5.0] * 4, [-2 + 1j, -2 - 1j, -6 + 2j, -6 - 2j]):
        L = ob.ackermann_observer_gain(plant.A, C, poles)
        assert np.allclose(L, np.ravel(ct.acker(plant.A.T, C.T, poles)), rtol=1e-7)
        # characteristic polynomial of A - L C, the robust test for repeated roots
        assert np.allclose(np.poly(plant.A - np.outer(L, C)), ob.monic_coefficients(poles), rtol=1e-8)


def test_ackermann_refuses_an_unobservable_pair():
    with pytest.raises(ValueError, match="not observable"):
        ob.ackermann_observer_gain(A, [[0, 0, 0, 1.0]], POLES)
    with pytest.raises(ValueError, match="conjugation"):
        ob.monic_coefficients([-1 + 1j, -2.0])


def test_separation_principle_on_table_12_1():
    K = JOINT.lqr_gains(TABLE_13_1_Q, TABLE_13_1_R)
    L = ob.ackermann_observer_gain(A, C, POLES)
    eight = np.linalg.eigvals(ob.output_feedback_matrix(A, B, C, K, L))
    union = np.concatenate([np.linalg.eigvals(A - B @ K[None, :]), np.linalg.eigvals(A - np.outer(L, C))])
    key = lambda p: p[np.lexsort((p.imag, p.real))]                                    # noqa: E731
    assert np.allclose(key(eight), key(union), rtol=1e-6, atol=1e-6)
    # a wrong stiffness in the plant breaks the separation: the eight poles move
    wrong = np.linalg.eigvals(ob.output_feedback_matrix(A, B, C, K, L, JOINT.with_parameters(k=0.5).A))
    assert not np.allclose(key(wrong), key(union), rtol=1e-3)


def test_simulation_matches_an_ode_solver():
    rng = np.random.default_rng(4)
    plant = _moderate(rng)
    K = plant.lqr_gains(np.eye(4), 1.0)
    L = ob.ackermann_observer_gain(plant.A, C, [-4.0, -5.0, -6.0, -7.0])
    t = np.linspace(0.0, 3.0, 61)
    x0, xhat0 = np.array([0.1, 0.0, 0.05, 0.0]), np.zeros(4)
    out = ob.simulate_output_feedback(plant.A, plant.B, C, K, L, x0, xhat0, t)
    x, xhat = out.x, out.xhat

    def rhs(_, z):
        xs, xh = z[:4], z[4:]
        u = -K @ xh
        y = C @ xs
        return np.concatenate([plant.A @ xs + plant.B.ravel() * u,
                               plant.A @ xh + plant.B.ravel() * u + L * (y - C @ xh)])

    sol = scipy.integrate.solve_ivp(rhs, (0, 3.0), np.concatenate([x0, xhat0]), t_eval=t, rtol=1e-10, atol=1e-12)
    assert np.allclose(x, sol.y[:4].T, atol=1e-8)
    assert np.allclose(xhat, sol.y[4:].T, atol=1e-8)


def test_estimate_error_decays_at_the_slowest_observer_pole():
    K = JOINT.lqr_gains(TABLE_13_1_Q, TABLE_13_1_R)
    L = ob.ackermann_observer_gain(A, C, POLES)
    t = np.linspace(0.0, 0.07, 701)
    out = ob.simulate_output_feedback(A, B, C, K, L, [0.0, 0.0, 0.0, 0.0], [0.01, 0.0, 0.0, 0.0], t)
    x, xhat = out.x, out.xhat
    err = np.linalg.norm(x - xhat, axis=1)
    late = t > 0.04                                                 # the -500 1/s mode has died out
    slope = np.polyfit(t[late], np.log(err[late]), 1)[0]           # the error's measured decay rate (1/s)
    assert slope == pytest.approx(POLES.max(), rel=2e-2)


def test_kalman_gain_is_pythoncontrols_lqe():
    G, QN, RN = B, 1e-6, 1e-8
    L, P = ob.kalman_gain(A, G, C, QN, RN)
    L_ct, P_ct, E = ct.lqe(A, G, C, QN, RN)
    assert np.allclose(L, np.ravel(L_ct), rtol=1e-6)
    assert np.allclose(P, P_ct, rtol=1e-6, atol=1e-12 * np.abs(P).max())
    assert np.all(ob.observer_poles(A, C, L).real < 0)


def test_stable_interval_edges():
    lo, hi = ob.stable_interval(lambda v: 0.5 < v < 3.0, 1.0, (0.01, 10.0), rtol=1e-8)
    assert lo == pytest.approx(0.5, abs=1e-7) and hi == pytest.approx(3.0, abs=1e-7)
    assert ob.stable_interval(lambda v: False, 1.0, (0.0, 2.0)) is None
    assert ob.stable_interval(lambda v: True, 1.0, (0.0, 2.0)) == (0.0, 2.0)
