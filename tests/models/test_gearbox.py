"""Gearbox relations against independent results: energy, power, Newton with a contact force, search."""
import doctest

import numpy as np
import pytest
import sympy
from scipy.optimize import minimize_scalar

from course.models import gearbox
from course.models.gearbox import (backdrive_damping, backdrive_inertia, derive_optimal_ratio, eta_from_reduction,
                                   load_acceleration, load_torque_at_motor, optimal_ratio, output_speed,
                                   output_torque, reflected_damping, reflected_inertia)

RNG = np.random.default_rng(20261212)
CASES = [(10 ** RNG.uniform(-6, -3), 10 ** RNG.uniform(-3, 0), 10 ** RNG.uniform(-7, -4), 10 ** RNG.uniform(-4, -1),
          10 ** RNG.uniform(-3, 0)) for _ in range(5)] + [(1e-5, 0.1, 1e-6, 1e-2, 0.01)]


def test_docstring_examples():
    assert doctest.testmod(gearbox).failed == 0


@pytest.mark.parametrize("J_M, J_L, B_M, B_L, eta", CASES)
def test_inertia_from_kinetic_energy(J_M, J_L, B_M, B_L, eta):
    w_M = 3.7
    w_L = eta * w_M                                   # theta_L = eta theta_M
    energy = 0.5 * J_M * w_M**2 + 0.5 * J_L * w_L**2
    assert reflected_inertia(J_M, J_L, eta) == pytest.approx(2 * energy / w_M**2, rel=1e-12)
    assert backdrive_inertia(J_M, J_L, eta) == pytest.approx(2 * energy / w_L**2, rel=1e-12)


@pytest.mark.parametrize("J_M, J_L, B_M, B_L, eta", CASES)
def test_damping_from_dissipated_power(J_M, J_L, B_M, B_L, eta):
    w_M = 2.1
    w_L = eta * w_M
    dissipated = B_M * w_M**2 + B_L * w_L**2
    assert reflected_damping(B_M, B_L, eta) == pytest.approx(dissipated / w_M**2, rel=1e-12)
    assert backdrive_damping(B_M, B_L, eta) == pytest.approx(dissipated / w_L**2, rel=1e-12)


@pytest.mark.parametrize("J_M, J_L, B_M, B_L, eta", CASES)
def test_power_is_conserved_through_the_box(J_M, J_L, B_M, B_L, eta):
    tau_in, w_in = 0.3, 250.0
    assert output_torque(tau_in, eta) * output_speed(w_in, eta) == pytest.approx(tau_in * w_in, rel=1e-12)
    # a torque on the output does, through the box, the same work as its motor-side equivalent
    tau_L = 4.0
    assert load_torque_at_motor(tau_L, eta) * w_in == pytest.approx(tau_L * output_speed(w_in, eta), rel=1e-12)


@pytest.mark.parametrize("J_M, J_L, B_M, B_L, eta", CASES)
def test_load_acceleration_from_newton_with_contact_force(J_M, J_L, B_M, B_L, eta):
    """Two gears of radii r_M, r_L (eta = r_M / r_L) pushed apart by a contact force F."""
    tau = 0.05
    r_M = 0.01
    r_L = r_M / eta
    # unknowns: motor acceleration a_M, load acceleration a_L, contact force F
    A = np.array([[J_M, 0.0, r_M],     # J_M a_M = tau - F r_M
                  [0.0, J_L, -r_L],    # J_L a_L = F r_L
                  [r_M, -r_L, 0.0]])   # rolling without slip: r_M a_M = r_L a_L
    a_M, a_L, F = np.linalg.solve(A, [tau, 0.0, 0.0])
    assert load_acceleration(tau, J_M, J_L, eta) == pytest.approx(a_L, rel=1e-9)
    assert reflected_inertia(J_M, J_L, eta) == pytest.approx(tau / a_M, rel=1e-9)
    # backdriving: a torque on the load shaft, the motor free
    a_M, a_L, F = np.linalg.solve(np.array([[J_M, 0.0, r_M], [0.0, J_L, -r_L], [r_M, -r_L, 0.0]]), [0.0, tau, 0.0])
    assert backdrive_inertia(J_M, J_L, eta) == pytest.approx(tau / a_L, rel=1e-9)


@pytest.mark.parametrize("J_M, J_L, B_M, B_L, eta", CASES)
def test_views_from_the_two_shafts_agree(J_M, J_L, B_M, B_L, eta):
    # the same kinetic energy expressed per motor speed or per load speed
    assert backdrive_inertia(J_M, J_L, eta) == pytest.approx(reflected_inertia(J_M, J_L, eta) / eta**2, rel=1e-12)
    assert backdrive_damping(B_M, B_L, eta) == pytest.approx(reflected_damping(B_M, B_L, eta) / eta**2, rel=1e-12)


@pytest.mark.parametrize("J_M, J_L, B_M, B_L, eta", CASES)
def test_optimal_ratio_by_numerical_search(J_M, J_L, B_M, B_L, eta):
    tau = 0.2
    # search in log(eta) so ratios over many decades are treated alike
    res = minimize_scalar(lambda x: -load_acceleration(tau, J_M, J_L, np.exp(x)), bounds=(-20, 20),
                          method="bounded", options={"xatol": 1e-10})
    assert optimal_ratio(J_M, J_L) == pytest.approx(np.exp(res.x), rel=1e-5)
    # and it is a maximum on a grid too
    grid = np.geomspace(1e-4, 1e4, 2001) * optimal_ratio(J_M, J_L)
    assert np.all(load_acceleration(tau, J_M, J_L, grid) <= load_acceleration(tau, J_M, J_L, optimal_ratio(J_M, J_L)))


def test_optimal_ratio_matches_inertia():
    J_M, J_L = 2e-5, 0.3
    eta = optimal_ratio(J_M, J_L)
    assert eta**2 * J_L == pytest.approx(J_M, rel=1e-12)   # reflected load equals the rotor


def test_sympy_derivation():
    d = derive_optimal_ratio()
    tau, J_M, J_L, eta = d["symbols"]
    assert sympy.simplify(d["eta_star"] - sympy.sqrt(J_M / J_L)) == 0
    assert sympy.simplify(sympy.diff(d["acceleration"], eta).subs(eta, d["eta_star"])) == 0
    assert d["second_derivative"].subs({tau: 1, J_M: 1, J_L: 1}) < 0
    values = {tau: 0.2, J_M: 3e-6, J_L: 0.02}
    assert float(d["peak"].subs(values)) == pytest.approx(
        load_acceleration(0.2, 3e-6, 0.02, optimal_ratio(3e-6, 0.02)), rel=1e-12)


def test_hundred_to_one_reduction():
    eta = eta_from_reduction(100)
    assert eta * 100 == pytest.approx(1.0)
    J_M = 1.3e-6
    # seen from the load, the rotor alone weighs 1/eta^2 as much; the torque grows by 1/eta
    assert backdrive_inertia(J_M, 0.0, eta) / J_M == pytest.approx(1 / eta**2, rel=1e-12)
    assert output_torque(1.0, eta) == pytest.approx(1 / eta, rel=1e-12)
    assert output_speed(1.0, eta) == pytest.approx(eta, rel=1e-12)


def test_arrays_broadcast():
    etas = np.array([0.01, 0.1, 1.0])
    assert reflected_inertia(1e-5, 0.1, etas).shape == (3,)
    assert isinstance(reflected_inertia(1e-5, 0.1, 0.1), float)


@pytest.mark.parametrize("bad", [0.0, -0.1, float("inf")])
def test_bad_ratio_is_refused(bad):
    with pytest.raises(ValueError, match="expected a ratio eta > 0"):
        reflected_inertia(1e-5, 0.1, bad)


def test_bad_inputs_for_optimal_ratio_and_reduction():
    with pytest.raises(ValueError, match="expected inertias > 0"):
        optimal_ratio(1e-5, 0.0)
    with pytest.raises(ValueError, match="expected a reduction"):
        eta_from_reduction(-5)
