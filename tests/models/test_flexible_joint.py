"""Tests of course.models.flexible_joint against independent results (sympy, numpy, python-control, scipy)."""
import control as ct
import numpy as np
import pytest
import scipy.linalg
import sympy as sp

from course.models.flexible_joint import (
    STIFFNESS_RANGE, TABLE_12_1, TABLE_12_1_TARGET, TABLE_13_1_INPUT_COSTS, TABLE_13_1_Q, TABLE_13_1_R,
    FlexibleJoint, MassSpringDamper, characteristic_polynomial_coefficients, identification_jacobian_symbolic,
    sort_poles, thesis_alpha, two_oscillator_coefficients, two_oscillator_poles,
)

NOMINAL = FlexibleJoint.table_12_1()
# a plant with moderate numbers, so that errors are not hidden by the Table 12.1 scales
MODERATE = FlexibleJoint(m=0.5, b=0.2, k=30.0, d_q=0.3, d_theta=0.1)
PLANTS = [NOMINAL, MODERATE]


def _ids(plants):
    return ["table_12_1" if p == NOMINAL else "moderate" for p in plants]


def test_matrices_follow_the_equations_of_motion():
    # apply the equations of motion to one state directly and compare with A x + B u
    j = MODERATE
    x = np.array([0.3, -1.2, 0.7, 2.0])
    u = 0.9
    q, qd, th, thd = x
    qdd = (-j.d_q * qd + j.k * (th - q)) / j.m
    thdd = (-j.d_theta * thd - j.k * (th - q) + u) / j.b
    np.testing.assert_allclose(j.A @ x + j.B.ravel() * u, [qd, qdd, thd, thdd])


@pytest.mark.parametrize("plant", PLANTS, ids=_ids(PLANTS))
def test_sympy_characteristic_polynomial_matches_numpy_poly(plant):
    rng = np.random.default_rng(1)
    for _ in range(3):
        K = rng.normal(size=4) * [1e3, 1.0, 1e3, 1.0]
        sym = characteristic_polynomial_coefficients(K, plant.parameters)
        sym = np.array([float(c) for c in sym])
        ref = np.poly(plant.closed_loop_A(K))[:0:-1]  # numpy: descending, leading 1 dropped
        np.testing.assert_allclose(sym, ref, rtol=1e-7)
        np.testing.assert_allclose(plant.characteristic_coefficients(K), ref, rtol=1e-7)


def test_thesis_eq_12_12_is_the_plus_alpha_convention():
    # the source prints eq. 12.12; we check which feedback sign it corresponds to
    m, b, k, d_q, d_t = sp.symbols("m b k d_q d_theta", positive=True)
    a1, a2, a3, a4 = sp.symbols("K1:5")
    printed = [-k / (m * b) * (a1 + a3),
               (-d_q * a3 - k * (a2 + a4 - d_q - d_t)) / (m * b),
               (d_q * d_t - m * a3 + k * (m + b) - d_q * a4) / (m * b),
               (m * d_t - m * a4 + d_q * b) / (m * b)]
    plus = characteristic_polynomial_coefficients(convention="u=+alpha x")
    minus = characteristic_polynomial_coefficients(convention="u=-Kx")
    assert all(sp.simplify(p - c) == 0 for p, c in zip(printed, plus))
    assert not all(sp.simplify(p - c) == 0 for p, c in zip(printed, minus))


def test_numeric_jacobian_matches_sympy_and_determinant():
    J_sym = identification_jacobian_symbolic()
    for plant in PLANTS:
        J, _ = plant.identification_system(**TABLE_12_1_TARGET)
        subs = dict(zip(sp.symbols("m b k d_q d_theta", positive=True), plant.parameters.values()))
        np.testing.assert_allclose(J, np.array(J_sym.subs(subs), dtype=float), rtol=1e-12)
        np.testing.assert_allclose(np.linalg.det(J), plant.k ** 2 / (plant.m ** 2 * plant.b ** 4), rtol=1e-9)
    # the thesis's J (u = +alpha x) is -J, and a 4x4 determinant is unchanged by the sign
    J_plus = identification_jacobian_symbolic("u=+alpha x")
    assert sp.simplify(J_plus + J_sym) == sp.zeros(4, 4)


def test_target_coefficients_against_expanded_product():
    s = sp.symbols("s")
    w1, w2, x1, x2 = 7.0, 3.0, 0.2, 0.9
    poly = sp.Poly(sp.expand((s ** 2 + 2 * x1 * w1 * s + w1 ** 2) * (s ** 2 + 2 * x2 * w2 * s + w2 ** 2)), s)
    ref = [float(c) for c in reversed(poly.all_coeffs())][:4]
    np.testing.assert_allclose(two_oscillator_coefficients(w1, w2, x1, x2), ref)
    np.testing.assert_allclose(two_oscillator_poles(w1, w2, x1, x2), sort_poles(np.roots(poly.all_coeffs())))


@pytest.mark.parametrize("plant", PLANTS, ids=_ids(PLANTS))
@pytest.mark.parametrize("target", [TABLE_12_1_TARGET, {"omega1": 40.0, "omega2": 9.0, "xi1": 0.3, "xi2": 0.95}])
def test_identification_agrees_with_place_and_acker(plant, target):
    K = plant.pole_placement_gains(**target)
    poles = two_oscillator_poles(**target)
    np.testing.assert_allclose(plant.closed_loop_poles(K), poles, rtol=1e-6)
    K_place = np.asarray(ct.place(plant.A, plant.B, poles)).ravel()
    K_acker = np.asarray(ct.acker(plant.A, plant.B, poles)).ravel()
    np.testing.assert_allclose(K, K_place, rtol=1e-5, atol=1e-6 * np.abs(K).max())
    np.testing.assert_allclose(K, K_acker, rtol=1e-5, atol=1e-6 * np.abs(K).max())


def test_thesis_alpha_sign():
    K = NOMINAL.pole_placement_gains(**TABLE_12_1_TARGET)
    alpha = thesis_alpha(K)
    np.testing.assert_allclose(np.linalg.eigvals(NOMINAL.A + NOMINAL.B @ alpha[None, :]).real.sum(),
                               NOMINAL.closed_loop_poles(K).real.sum())


@pytest.mark.parametrize("plant", PLANTS, ids=_ids(PLANTS))
@pytest.mark.parametrize("R", TABLE_13_1_INPUT_COSTS)
def test_lqr_gains_agree_with_scipy_and_solve_the_riccati_equation(plant, R):
    Q = TABLE_13_1_Q
    K = plant.lqr_gains(Q, R)
    S = scipy.linalg.solve_continuous_are(plant.A, plant.B, Q, np.array([[R]]))
    np.testing.assert_allclose(K, (plant.B.T @ S).ravel() / R, rtol=1e-6)
    residual = plant.riccati_residual(S, Q, R)
    scale = np.abs(S @ plant.A).max()
    assert np.abs(residual).max() < 1e-8 * scale
    np.testing.assert_allclose(plant.riccati_solution(Q, R), S)
    assert np.all(plant.closed_loop_poles(K).real < 0)


def test_lqr_gains_fall_as_input_cost_rises():
    norms = [np.linalg.norm(NOMINAL.lqr_gains(TABLE_13_1_Q, R)) for R in TABLE_13_1_INPUT_COSTS]
    assert norms[0] > norms[1] > norms[2]


def test_perturbed_plant_poles_against_roots_of_sympy_polynomial():
    K = NOMINAL.pole_placement_gains(**TABLE_12_1_TARGET)
    real = NOMINAL.with_parameters(k=0.600)
    coeffs = [float(c) for c in characteristic_polynomial_coefficients(K, real.parameters)]
    ref = sort_poles(np.roots([1.0] + coeffs[::-1]))
    np.testing.assert_allclose(real.closed_loop_poles(K), ref, rtol=1e-6)
    np.testing.assert_allclose(NOMINAL.real_plant_poles(K, k=0.600), ref, rtol=1e-6)
    with pytest.raises(ValueError, match="real-plant parameters"):
        NOMINAL.real_plant_poles(K, stiffness=0.6)
    # the design is fragile: 0.8 % less stiffness destabilises it
    assert real.closed_loop_poles(K).real.max() > 0
    assert NOMINAL.closed_loop_poles(K).real.max() < 0


def test_root_locus_rows_are_eigenvalues_of_each_plant():
    K = NOMINAL.pole_placement_gains(**TABLE_12_1_TARGET)
    ks = np.linspace(*STIFFNESS_RANGE, 5)
    locus = NOMINAL.root_locus(K, "k", ks)
    for k, row in zip(ks, locus):
        p = FlexibleJoint(**{**TABLE_12_1, "k": k})
        A_cl = p.A - p.B @ K[None, :]
        np.testing.assert_allclose(row, sort_poles(np.linalg.eigvals(A_cl)), rtol=1e-9)
    open_loop = NOMINAL.root_locus(None, "d_q", [TABLE_12_1["d_q"]])
    np.testing.assert_allclose(open_loop[0], NOMINAL.open_loop_poles())
    with pytest.raises(ValueError, match="parameter must be one of"):
        NOMINAL.root_locus(K, "stiffness", ks)


def test_setpoint_response_matches_python_control_simulation():
    K = NOMINAL.lqr_gains(TABLE_13_1_Q, 1.0)
    t = np.linspace(0.0, 0.3, 301)
    out = NOMINAL.setpoint_response(K, 0.5, t)
    x, u = out.x, out.u
    # second method: x' = (A - BK) x + B K x_des, simulated by python-control from rest
    x_des = np.array([0.5, 0.0, 0.5, 0.0])
    sys = ct.ss(NOMINAL.closed_loop_A(K), NOMINAL.B, np.eye(4), 0)
    resp = ct.forced_response(sys, timepts=t, inputs=np.full_like(t, K @ x_des), initial_state=np.zeros(4))
    np.testing.assert_allclose(x, resp.states.T, atol=1e-6)
    np.testing.assert_allclose(u, -(x - x_des) @ K, atol=1e-9)


def test_gain_shape_is_checked():
    with pytest.raises(ValueError, match="expected 4 state-feedback gains"):
        NOMINAL.closed_loop_A([1.0, 2.0])
    with pytest.raises(ValueError, match="must be positive"):
        FlexibleJoint(m=0.0)


def test_mass_spring_damper_placement_and_lqr():
    msd = MassSpringDamper(m=2.0, k=5.0, d=0.4)
    alpha, beta = msd.pole_placement_gains(3.0, 0.6)
    # closed loop x'' + (d+beta)/m x' + (k+alpha)/m x: compare with the target oscillator
    np.testing.assert_allclose([(msd.k + alpha) / msd.m, (msd.d + beta) / msd.m], [9.0, 2 * 0.6 * 3.0])
    np.testing.assert_allclose(msd.closed_loop_poles([alpha, beta]), sort_poles(np.roots([1, 3.6, 9.0])))
    Q, R = np.diag([4.0, 1.0]), 0.5
    K = msd.lqr_gains(Q, R)
    S = scipy.linalg.solve_continuous_are(msd.A, msd.B, Q, np.array([[R]]))
    np.testing.assert_allclose(K, (msd.B.T @ S).ravel() / R, rtol=1e-8)
    x = msd.initial_response(K, [1.0, 0.0], np.linspace(0, 2, 50)).x
    resp = ct.initial_response(ct.ss(msd.closed_loop_A(K), msd.B, np.eye(2), 0),
                               timepts=np.linspace(0, 2, 50), initial_state=[1.0, 0.0])
    np.testing.assert_allclose(x, resp.states.T, atol=1e-6)


# --- the thesis's printed values: the source prints X; we check whether our value agrees ----------------------

def test_worked_example_verdicts_follow_independent_computations():
    from course.examples.flexible_joint import (
        PRINTED_GAINS_12_18, PRINTED_LQR_13_11, PRINTED_POLES_12_17, worked_examples,
    )
    verdict = {ex.key.split(".", 1)[1]: ex.agrees for ex in worked_examples()}
    # eq. 12.17: roots of the two target oscillators, found by numpy from the expanded quartic
    t = TABLE_12_1_TARGET
    roots = np.roots(np.polymul([1, 2 * t["xi1"] * t["omega1"], t["omega1"] ** 2],
                                [1, 2 * t["xi2"] * t["omega2"], t["omega2"] ** 2]))
    printed_matches = np.allclose(sort_poles(roots), sort_poles(PRINTED_POLES_12_17), rtol=0.02)
    assert verdict["nominal_poles_12_17"] == printed_matches
    # eq. 12.18: gains from control.place (a different algorithm than the identification)
    K_place = np.ravel(ct.place(NOMINAL.A, NOMINAL.B, roots))
    assert verdict["gains_12_18"] == bool(np.allclose(-K_place, PRINTED_GAINS_12_18, rtol=0.01))
    # eq. 13.11: gains from scipy's Riccati solver with Table 12.1 damping
    S = scipy.linalg.solve_continuous_are(NOMINAL.A, NOMINAL.B, TABLE_13_1_Q, np.array([[TABLE_13_1_R]]))
    K_scipy = (NOMINAL.B.T @ S).ravel() / TABLE_13_1_R
    assert verdict["lqr_gains_13_11"] == bool(np.allclose(K_scipy, PRINTED_LQR_13_11, rtol=0.02))


@pytest.mark.parametrize("d", [0.0, 3e-4, 1.2e-3, 5e-3])
@pytest.mark.parametrize("R", TABLE_13_1_INPUT_COSTS)
def test_lqr_rigid_mode_gain_does_not_depend_on_damping(d, R):
    # return-difference argument: (K v)^2 = v^T Q v / R for the null vector v of A
    plant = NOMINAL.with_parameters(d_q=d, d_theta=d)
    K = plant.lqr_gains(TABLE_13_1_Q, R)
    v = np.array([1.0, 0.0, 1.0, 0.0])
    np.testing.assert_allclose(np.linalg.norm(plant.A @ v), 0.0, atol=1e-9)
    np.testing.assert_allclose(K @ v, np.sqrt(v @ TABLE_13_1_Q @ v / R), rtol=1e-6)


def test_placement_design_is_stable_only_near_the_nominal_stiffness():
    K = NOMINAL.pole_placement_gains(**TABLE_12_1_TARGET)
    ks = np.array([0.59, 0.600, 0.605, 0.61, 0.7])
    worst = NOMINAL.root_locus(K, "k", ks).real.max(axis=1)
    assert list(worst < 0) == [False, False, True, False, False]
    K_lqr = NOMINAL.lqr_gains(TABLE_13_1_Q, TABLE_13_1_R)
    assert np.all(NOMINAL.root_locus(K_lqr, "k", np.linspace(*STIFFNESS_RANGE, 25)).real < 0)


# --- stable stiffness window (issue 16 item 1) --------------------------------------------------

def test_stable_interval_matches_a_dense_grid():
    joint = FlexibleJoint.table_12_1()
    K = joint.pole_placement_gains(100.0, 30.0, 0.7, 0.7)
    lo, hi = joint.stable_interval(K, bounds=(0.05, 5.0))
    grid = np.linspace(0.6048, 0.6052, 4001)
    ok = np.array([joint.with_parameters(k=k).closed_loop_poles(K).real.max() < 0 for k in grid])
    step = grid[1] - grid[0]
    assert grid[ok].min() == pytest.approx(lo, abs=step) and grid[ok].max() == pytest.approx(hi, abs=step)
    assert np.all(ok[(grid > lo + step) & (grid < hi - step)])          # one connected window


def test_window_widens_as_the_targets_approach_the_open_loop_poles():
    joint = FlexibleJoint.table_12_1()

    def width(K):
        lo, hi = joint.stable_interval(K, bounds=(0.05, 5.0))
        return hi - lo
    slow = width(joint.pole_placement_gains(30.0, 10.0, 0.7, 0.7))
    nominal = width(joint.pole_placement_gains(100.0, 30.0, 0.7, 0.7))
    faster = width(joint.pole_placement_gains(1000.0, 30.0, 0.7, 0.7))
    assert slow < nominal < faster
    assert slow / joint.k == pytest.approx(3.7e-6, rel=0.02) and nominal / joint.k == pytest.approx(1.35e-4, rel=0.02)
    assert joint.stable_interval(joint.pole_placement_gains(1000.0, 30.0, 0.7, 0.7), bounds=(0.05, 5.0)) == \
        pytest.approx((0.544, 0.607), abs=1e-3)
    # keep the two fast open-loop poles, move only the rigid pair: stable over the whole search range
    fast = np.sort(joint.open_loop_poles().real)[:2]
    poles = np.concatenate([fast, -0.7 * 30.0 + np.array([1j, -1j]) * 30.0 * np.sqrt(1 - 0.7**2)])
    K = np.ravel(ct.place(joint.A, joint.B, poles))
    assert joint.stable_interval(K, bounds=(0.3, 1.5)) == (0.3, 1.5)


def test_stable_interval_refuses_an_unstable_start():
    joint = FlexibleJoint.table_12_1()
    K = joint.pole_placement_gains(100.0, 30.0, 0.7, 0.7)
    assert joint.with_parameters(k=0.600).stable_interval(K) is None
    with pytest.raises(ValueError):
        joint.stable_interval(K, bounds=(0.7, 0.8))
