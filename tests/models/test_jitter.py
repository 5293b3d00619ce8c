"""course.models.jitter against python-control's sampled loop and a direct numerical integration."""
import control as ct
import numpy as np
import pytest
from scipy.integrate import solve_ivp

from course.models import latency as lat
from course.models.jitter import (growth_per_sample, jitter_step_matrices, jittered_step_response,
                                  worst_periodic_growth)

A, K, T = 2.0, 3.0, 0.25


@pytest.mark.parametrize("d", [0, 1, 2])
def test_a_fixed_whole_delay_is_the_z_domain_loop(d):
    # fraction 0: the command acts for the whole period, d periods late: the loop z^-d G_zoh(z).
    t, theta = jittered_step_response(A, K, T, np.zeros(60), d=d)
    _, expected = ct.step_response(lat.discrete_closed_loop(A, K, T, d), T * np.arange(61))
    np.testing.assert_allclose(theta, np.ravel(expected), atol=1e-9)
    M, _ = jitter_step_matrices(A, K, T, 0.0, d)
    modes = np.sort_complex(np.linalg.eigvals(M)[np.abs(np.linalg.eigvals(M)) > 1e-9])
    np.testing.assert_allclose(modes, np.sort_complex(lat.discrete_poles(A, K, T, d)), atol=1e-8)


def _integrate(fractions, d, r=1.0):
    """The same loop, integrated by solve_ivp with the command switched at each arrival time."""
    n = len(fractions)
    x, commands, out = np.zeros(2), [0.0] * (d + 1), [0.0]
    for k in range(n):
        commands.append(r - x[0])                  # u_k, computed at kT
        old, new = commands[-d - 2], commands[-d - 1]
        for u, span in ((old, (0.0, fractions[k])), (new, (fractions[k], T))):
            if span[1] > span[0]:
                x = solve_ivp(lambda _, y: [y[1], -A * y[1] + K * u], span, x, rtol=1e-11, atol=1e-13).y[:, -1]
        out.append(x[0])
    return np.array(out)


@pytest.mark.parametrize("d", [0, 1])
def test_random_delays_agree_with_direct_integration(d):
    fractions = np.random.default_rng(7).uniform(0, T, 40)
    _, theta = jittered_step_response(A, K, T, fractions, d=d)
    np.testing.assert_allclose(theta, _integrate(fractions, d), atol=1e-8)


def test_growth_of_one_fraction_is_the_fixed_loops_radius():
    assert growth_per_sample(A, K, T, [0.0], d=1) == pytest.approx(lat.spectral_radius(A, K, T, d=1), rel=1e-9)
    g, pattern = worst_periodic_growth(A, K, T, grid=5)
    assert g >= max(growth_per_sample(A, K, T, [f]) for f in T * np.arange(5) / 5) - 1e-12
    assert len(pattern) == 2


@pytest.mark.parametrize("bad", [dict(fraction=0.25), dict(fraction=-0.01), dict(d=0.5), dict(T=0.0)])
def test_bad_arguments_are_refused(bad):
    args = dict(a=A, K=K, T=T, fraction=0.1, d=0) | bad
    with pytest.raises(ValueError):
        jitter_step_matrices(**args)
