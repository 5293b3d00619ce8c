"""Variable latency (jitter) in the sampled arm loop, simulated exactly between samples.

The loop of :mod:`course.models.latency` (plant ``K/(s(s+a))``, unity feedback, zero-order hold, period
``T``) with a delay that changes from sample to sample: the command computed at ``kT`` from the error
``r - theta(kT)`` reaches the motor at ``kT + d T + f_k``, a whole number ``d`` of periods plus a fraction
``0 <= f_k < T`` that varies. Between two samples the input is piecewise constant, so one period is an
exact linear map of the state ``z_k = [theta_k, omega_k, u_{k-1}, ..., u_{k-d-1}]``: matrix exponentials,
no numerical integration.
"""
import numpy as np
from scipy.linalg import expm

from course.models.timeresp import TimeResponse

__all__ = ["jitter_step_matrices", "jittered_step_response", "growth_per_sample",
           "worst_periodic_growth"]


def _hold(a, K, h):
    """State transition and input integral of ``theta'' = -a theta' + K u`` over ``h`` seconds."""
    aug = np.zeros((3, 3))
    aug[0, 1], aug[1, 1], aug[1, 2] = 1.0, -a, K
    e = expm(aug * h)
    return e[:2, :2], e[:2, 2]


def _check(a, K, T, f, d):
    a, K, T, f = float(a), float(K), float(T), float(f)
    if not T > 0:
        raise ValueError(f"expected a sampling period T > 0; got T={T!r}")
    if not 0.0 <= f < T:
        raise ValueError(f"expected the delay's fraction of a period in [0, T) = [0, {T:g}); got {f!r}")
    if int(d) != d or d < 0:
        raise ValueError(f"expected a whole number of delay periods d >= 0; got d={d!r}")
    return a, K, T, f, int(d)


def jitter_step_matrices(a, K, T, fraction, d=0):
    """Return ``(M, N)`` with ``z_{k+1} = M z_k + N r`` for one period whose command arrives ``fraction`` late.

    The state is ``z_k = [theta(kT), omega(kT), u_{k-1}, ..., u_{k-d-1}]`` (``d + 3`` entries), and the
    controller computes ``u_k = r - theta(kT)``. During ``[kT, kT + fraction)`` the motor still gets
    ``u_{k-d-1}``; from ``kT + fraction`` on it gets ``u_{k-d}``.

    Parameters
    ----------
    a, K : float
        Plant ``K/(s(s+a))`` [1/s, 1/s^2].
    T : float
        Sampling period [s].
    fraction : float
        The varying part of the delay, in ``[0, T)`` [s].
    d : int, optional
        Whole periods of delay (default 0).

    Returns
    -------
    M : ndarray, shape (d + 3, d + 3)
    N : ndarray, shape (d + 3,)

    Examples
    --------
    >>> M, N = jitter_step_matrices(2.0, 0.5, 0.1, 0.0)
    >>> M.shape, N.shape
    ((3, 3), (3,))
    """
    a, K, T, f, d = _check(a, K, T, fraction, d)
    n = d + 3
    phi, _ = _hold(a, K, T)
    phi_late, gamma_late = _hold(a, K, T - f)      # from the arrival to the next sample
    _, gamma_early = _hold(a, K, f)                # from the sample to the arrival
    M, N = np.zeros((n, n)), np.zeros(n)
    M[:2, :2] = phi
    M[:2, 2 + d] += phi_late @ gamma_early          # the old command u_{k-d-1}, until it is replaced
    if d == 0:                                      # the new command is u_k = r - theta_k itself
        M[:2, 0] -= gamma_late
        N[:2] = gamma_late
    else:
        M[:2, 2 + d - 1] += gamma_late              # u_{k-d}, computed d periods ago
    M[2, 0], N[2] = -1.0, 1.0                       # store u_k = r - theta_k
    for j in range(1, d + 1):                       # shift the older commands down the register
        M[2 + j, 2 + j - 1] = 1.0
    return M, N


def jittered_step_response(a, K, T, fractions, d=0, r=1.0):
    """Return the arm angle at every sample for a step ``r`` when period ``k``'s delay is ``d T + fractions[k]``.

    Parameters
    ----------
    a, K, T : float
        Plant and sampling period, as in :func:`jitter_step_matrices`.
    fractions : array_like
        One delay fraction per period, each in ``[0, T)`` [s]; its length is the number of periods.
    d : int, optional
        Whole periods of delay.
    r : float, optional
        Step size [rad].

    Returns
    -------
    TimeResponse
        Unpacks as ``t, y``: the ``len(fractions) + 1`` sampling instants ``k T`` from 0 [s] and the arm
        angle at them [rad], starting at rest; the angle is also named ``theta``.

    Examples
    --------
    >>> t, theta = jittered_step_response(2.0, 0.5, 0.1, [0.05] * 400)
    >>> round(float(theta[-1]), 3)
    1.0
    """
    fractions = np.asarray(fractions, dtype=float).ravel()
    z = np.zeros(int(d) + 3)
    theta = [0.0]
    for f in fractions:
        M, N = jitter_step_matrices(a, K, T, f, d)
        z = M @ z + N * r
        theta.append(z[0])
    theta = np.asarray(theta)
    return TimeResponse(T * np.arange(fractions.size + 1), theta, signals={"theta": theta})


def growth_per_sample(a, K, T, fractions, d=0):
    """Return the average growth per period of the repeated delay sequence ``fractions``.

    The ``p``-th root of the spectral radius of ``M(f_p) ... M(f_1)``: below 1 the loop that repeats
    this pattern forever converges, above 1 it diverges. For one fraction it is the spectral radius of
    the loop with that fixed delay.

    Parameters
    ----------
    a, K, T : float
    fractions : array_like
        The repeating pattern, each in ``[0, T)`` [s].
    d : int, optional

    Returns
    -------
    float

    Examples
    --------
    >>> bool(growth_per_sample(2.0, 0.5, 0.1, [0.0, 0.09]) < 1)
    True
    """
    fractions = np.atleast_1d(np.asarray(fractions, dtype=float))
    product = np.eye(int(d) + 3)
    for f in fractions:
        product = jitter_step_matrices(a, K, T, f, d)[0] @ product
    return float(np.max(np.abs(np.linalg.eigvals(product))) ** (1.0 / fractions.size))


def worst_periodic_growth(a, K, T, d=0, grid=11, period=2):
    """Search every repeating pattern of ``period`` delays on a grid of fractions for the fastest growth.

    Parameters
    ----------
    a, K, T : float
    d : int, optional
    grid : int, optional
        Fractions ``0, T/grid, ..., (grid - 1) T/grid`` are tried.
    period : int, optional
        Length of the repeating pattern (``grid ** period`` patterns).

    Returns
    -------
    growth : float
        The largest :func:`growth_per_sample` found.
    pattern : tuple of float
        The pattern that gives it.

    Examples
    --------
    >>> g, pattern = worst_periodic_growth(2.0, 0.5, 0.1, grid=4)
    >>> bool(g < 1), len(pattern)
    (True, 2)
    """
    fractions = T * np.arange(int(grid)) / int(grid)
    best, best_pattern = -np.inf, None
    for index in np.ndindex(*([int(grid)] * int(period))):
        pattern = tuple(float(fractions[i]) for i in index)
        g = growth_per_sample(a, K, T, pattern, d)
        if g > best:
            best, best_pattern = g, pattern
    return best, best_pattern
