"""The direct-drive arm: loop constants, classification, and step metrics measured on a simulated
response compared with closed-form second-order results."""
import math

import control
import numpy as np
import pytest
from scipy.optimize import brentq

from course.models.closed_loop import closed_loop
from course.models.direct_drive import (CLASSIFY_TOLERANCE, DirectDriveArm, damping_for_overshoot,
                                        overshoot_for_damping, step_metrics)

# (K, a) covering the three regimes; zeta = a / (2 sqrt K)
CASES = [(4.0, 1.0), (25.0, 2.0), (1.0, 2.0), (9.0, 6.0), (0.5, 2.0), (2.0, 10.0), (100.0, 1.0)]


def analytic_step(K, a):
    """Closed-form unit-step response of K/(s^2 + a s + K), written from the pole locations."""
    wn, zeta = math.sqrt(K), a / (2 * math.sqrt(K))
    if abs(zeta - 1) < 1e-12:
        return lambda t: 1 - (1 + wn * t) * np.exp(-wn * t)
    if zeta < 1:
        wd = wn * math.sqrt(1 - zeta**2)
        return lambda t: 1 - np.exp(-zeta * wn * t) * (np.cos(wd * t) + zeta / math.sqrt(1 - zeta**2) * np.sin(wd * t))
    p1, p2 = np.roots([1, a, K]).real
    return lambda t: 1 + (p2 * np.exp(p1 * t) - p1 * np.exp(p2 * t)) / (p1 - p2)


def first_time(f, level, t_max):
    """First t with f(t) = level: scan then refine with brentq (an independent root finder)."""
    grid = np.linspace(0, t_max, 200001)
    values = f(grid) - level
    i = np.flatnonzero(np.sign(values[1:]) != np.sign(values[:-1]))[0]
    return brentq(lambda x: f(x) - level, grid[i], grid[i + 1], xtol=1e-13)


def last_exit_time(f, band, t_max):
    grid = np.linspace(0, t_max, 400001)
    out = np.flatnonzero(np.abs(f(grid) - 1) > band)
    i = out[-1]
    edge = 1 + math.copysign(band, f(grid[i]) - 1)
    return brentq(lambda x: f(x) - edge, grid[i], grid[i + 1], xtol=1e-13)


@pytest.mark.parametrize("K,a", CASES)
def test_constants_from_A_J_B(K, a):
    J = 0.37
    arm = DirectDriveArm(A=K * J, J=J, B=a * J)
    assert arm.K == pytest.approx(K) and arm.a == pytest.approx(a)
    assert arm.natural_frequency == pytest.approx(math.sqrt(K))
    assert arm.damping_ratio == pytest.approx(a / (2 * math.sqrt(K)))


@pytest.mark.parametrize("K,a", CASES)
def test_transfer_functions_match_control_feedback(K, a):
    arm = DirectDriveArm.from_K_a(K, a, J=2.0)
    expected = control.feedback(control.tf([K], [1, a, 0]), 1)
    w = np.logspace(-2, 2, 21)
    np.testing.assert_allclose(arm.closed_loop()(1j * w), expected(1j * w), rtol=1e-10)
    np.testing.assert_allclose(arm.open_loop()(1j * w), K / ((1j * w) * (1j * w + a)), rtol=1e-10)
    np.testing.assert_allclose(np.sort_complex(arm.poles()), np.sort_complex(np.roots([1, a, K])), atol=1e-9)


@pytest.mark.parametrize("K,a", CASES)
def test_classification_follows_discriminant(K, a):
    disc = a**2 - 4 * K  # sign of the discriminant of s^2 + a s + K
    expected = "underdamped" if disc < 0 else "overdamped" if disc > 0 else "critically damped"
    assert DirectDriveArm.from_K_a(K, a).classify() == expected


def test_classification_tolerance_is_documented_and_used():
    near = DirectDriveArm.from_K_a(1.0, 2.0 * (1 + CLASSIFY_TOLERANCE / 2))
    assert near.classify() == "critically damped"
    assert near.classify(tol=0.0) == "overdamped"
    assert DirectDriveArm.from_K_a(1.0, 2.0 * (1 + 10 * CLASSIFY_TOLERANCE)).classify() == "overdamped"


@pytest.mark.parametrize("K,a", CASES)
def test_simulated_response_matches_closed_form(K, a):
    arm = DirectDriveArm.from_K_a(K, a)
    t, y = arm.step_response(n=4001)
    np.testing.assert_allclose(y, analytic_step(K, a)(t), atol=1e-6)


@pytest.mark.parametrize("zeta", [0.05, 0.5, 1.0 - 1e-7, 1.0, 1.0 + 1e-9, 1.0 + 1e-4, 1.3, 3.0, 8.0])
def test_step_response_matches_python_control_simulation(zeta):
    # the closed form against python-control's simulation of the same loop (an independent method),
    # including loops within rounding of critical damping and very heavy damping
    K = 3.7
    arm = DirectDriveArm.from_K_a(K, 2 * zeta * math.sqrt(K), J=0.03)
    t, y = arm.step_response(n=2001)
    simulated = control.step_response(arm.closed_loop(), timepts=t).outputs
    np.testing.assert_allclose(y, np.squeeze(simulated), atol=1e-9)
    assert np.all(np.isfinite(y))


@pytest.mark.parametrize("K,a", CASES)
def test_measured_metrics_match_closed_form(K, a):
    arm = DirectDriveArm.from_K_a(K, a)
    m = arm.step_metrics()
    f = analytic_step(K, a)
    t_max = arm.step_response(n=2)[0][-1]
    zeta, wn = arm.damping_ratio, arm.natural_frequency
    assert m.final_value == pytest.approx(1.0)
    if zeta < 1:
        assert m.overshoot == pytest.approx(100 * math.exp(-math.pi * zeta / math.sqrt(1 - zeta**2)), rel=1e-4)
        assert m.peak_time == pytest.approx(math.pi / (wn * math.sqrt(1 - zeta**2)), rel=2e-3)
    else:
        assert m.overshoot == pytest.approx(0.0, abs=1e-6)
    rise = first_time(f, 0.9, t_max) - first_time(f, 0.1, t_max)
    assert m.rise_time == pytest.approx(rise, rel=1e-4)
    assert m.settling_time == pytest.approx(last_exit_time(f, 0.02, t_max), rel=1e-3)


def test_settling_time_near_four_time_constants_for_light_damping():
    # The rule of thumb 4/(zeta wn) bounds the envelope's 2 % time; the measured time sits at or below it.
    arm = DirectDriveArm.from_K_a(100.0, 1.0)
    bound = -math.log(0.02 * math.sqrt(1 - arm.damping_ratio**2)) / (arm.damping_ratio * arm.natural_frequency)
    assert arm.step_metrics().settling_time <= bound + 1e-6


@pytest.mark.parametrize("overshoot", [1.0, 5.0, 16.3, 40.0, 80.0])
def test_gain_for_overshoot_gives_that_overshoot_in_simulation(overshoot):
    arm = DirectDriveArm(A=1.0, J=0.2, B=0.6)
    tuned = DirectDriveArm(arm.gain_for_overshoot(overshoot), arm.J, arm.B)
    assert tuned.step_metrics().overshoot == pytest.approx(overshoot, rel=1e-3)


@pytest.mark.parametrize("zeta", [0.05, 0.3, 0.7071, 0.95])
def test_overshoot_formula_round_trip(zeta):
    assert damping_for_overshoot(overshoot_for_damping(zeta)) == pytest.approx(zeta, rel=1e-12)


def test_step_metrics_on_a_first_order_lag():
    # 10-90 % of 1 - exp(-t/T) is T ln 9; 2 % settling is T ln 50; never overshoots.
    T = 0.7
    t = np.linspace(0, 20 * T, 50001)
    m = step_metrics(t, 1 - np.exp(-t / T), final_value=1.0)
    assert m.rise_time == pytest.approx(T * math.log(9), rel=1e-6)
    assert m.settling_time == pytest.approx(T * math.log(50), rel=1e-5)
    assert m.overshoot == 0.0


def test_step_metrics_of_unsettled_record_is_infinite():
    t = np.linspace(0, 5, 501)
    assert math.isinf(step_metrics(t, 1 - np.cos(t), final_value=1.0).settling_time)


def test_bad_parameters_rejected():
    with pytest.raises(ValueError, match="J > 0"):
        DirectDriveArm(1.0, 0.0, 1.0)
    with pytest.raises(ValueError, match="undamped"):
        DirectDriveArm(1.0, 1.0, 0.0).step_metrics()
    with pytest.raises(ValueError, match="between 0 and 100"):
        damping_for_overshoot(120.0)


def test_closed_loop_is_the_generic_formula():
    arm = DirectDriveArm(3.0, 1.5, 0.75)
    generic = closed_loop(([arm.K], [1, arm.a, 0]))
    np.testing.assert_allclose(arm.closed_loop().den[0][0], generic.den[0][0])
