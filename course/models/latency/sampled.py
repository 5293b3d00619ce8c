"""The sampled loop (zero-order hold, period ``T``, ``d`` samples of delay) and the z-domain.

:func:`largest_stable_gain` bisects on the spectral radius; :func:`unit_circle_crossing_gains`
finds the same gain from the root-locus crossing of ``|z| = 1``.
"""
from __future__ import annotations

import functools
import math

import numpy as np
import control as ct
from scipy import optimize

from course.models.latency.response import open_loop

__all__ = [
    "alias_frequency",
    "discrete_open_loop",
    "discrete_closed_loop",
    "discrete_poles",
    "spectral_radius",
    "largest_stable_gain",
    "unit_circle_crossing_gains",
]


def alias_frequency(f, fs):
    """Return the frequency in ``[0, fs/2]`` that a sinusoid of frequency ``f`` appears at after sampling at ``fs``.

    Parameters
    ----------
    f : float or array_like
        Signal frequency [Hz].
    fs : float
        Sampling frequency [Hz].

    Returns
    -------
    ndarray or float
        Apparent frequency [Hz]; equal to ``f`` only when ``f <= fs/2``.

    Examples
    --------
    >>> float(alias_frequency(9.0, 10.0))
    1.0
    """
    f = np.asarray(f, dtype=float)
    return np.abs(f - fs * np.round(f / fs))


@functools.lru_cache(maxsize=256)
def _zoh_unit_plant(a, T):
    """Numerator and denominator of the ZOH-sampled ``1/(s(s+a))`` (the loop gain scales the numerator).

    In closed form, with ``p = exp(-a T)``: ``((a T - 1 + p) z + (1 - p - a T p)) / (a^2 (z - 1)(z - p))``,
    ``1 - p`` taken with ``expm1``: 1.4 us against 0.36 ms for ``control.sample_system``, and nearer the
    exact coefficients (relative error 3e-14 against python-control's up to 3e-8 for 0.01 <= a T < 2 and
    a up to 3000; 2e-12 on the lab's range). Below ``|a T| = 1e-6`` (``a = 0`` too) the two differences
    cancel, and ``control.sample_system`` does the sampling.
    """
    aT = a * T
    if abs(aT) < 1e-6:
        plant = ct.sample_system(open_loop(a, 1.0), T, method="zoh")
        num = np.atleast_1d(np.squeeze(plant.num[0][0])).astype(float)
        den = np.atleast_1d(np.squeeze(plant.den[0][0])).astype(float)
        return num, den
    p = math.exp(-aT)
    one_minus_p = -math.expm1(-aT)
    num = np.array([aT - one_minus_p, one_minus_p - aT * p]) / (a * a)
    den = np.array([1.0, -(1.0 + p), p])
    return num, den


def _check_discrete(T, d):
    T = float(T)
    if not T > 0:
        raise ValueError(f"expected a sampling period T > 0; got T={T!r}")
    if int(d) != d or d < 0:
        raise ValueError(f"expected a whole number of delay samples d >= 0; got d={d!r}")
    return T, int(d)


def discrete_open_loop(a, K, T, d=0):
    """Return the sampled open loop ``z^-d G_zoh(z)`` of ``K/(s(s+a))`` as a discrete ``TransferFunction``.

    The plant is sampled with a zero-order hold (what ``control.sample_system`` does with method ``"zoh"``,
    in closed form); the computation delay of ``d`` periods is the factor ``z^-d``.

    Parameters
    ----------
    a, K : float
    T : float
        Sampling period [s].
    d : int, optional
        Delay in samples (default 0).

    Returns
    -------
    control.TransferFunction
        With ``dt = T``.

    Examples
    --------
    >>> L = discrete_open_loop(2.0, 0.5, 0.1, d=1)
    >>> L.dt, L.den[0][0].size
    (0.1, 4)
    """
    T, d = _check_discrete(T, d)
    num, den = _zoh_unit_plant(float(a), T)
    return ct.tf(float(K) * num, np.concatenate([den, np.zeros(d)]), T)


def discrete_closed_loop(a, K, T, d=0):
    """Return the sampled closed loop ``L / (1 + L)`` with ``L`` from :func:`discrete_open_loop`.

    Built from the polynomials, ``K num(z) / (z^d den(z) + K num(z))``: what ``control.feedback(L, 1)``
    returns, in a twentieth of its time.

    Parameters
    ----------
    a, K : float
    T : float
        Sampling period [s].
    d : int, optional
        Delay in samples.

    Returns
    -------
    control.TransferFunction
        With ``dt = T`` and ``d + 2`` poles.

    Examples
    --------
    >>> discrete_closed_loop(2.0, 0.5, 0.1, d=2).poles().size
    4
    """
    T, d = _check_discrete(T, d)
    num, den = _zoh_unit_plant(float(a), T)
    loop_num = float(K) * num
    return ct.tf(loop_num, np.polyadd(np.concatenate([den, np.zeros(d)]), loop_num), T)


def discrete_poles(a, K, T, d=0):
    """Return the closed-loop poles of the sampled loop, the roots of ``z^d den(z) + num(z)``.

    Computed from the characteristic polynomial directly (not via ``feedback``) so that no
    cancellation or realisation detail can hide a pole.

    Parameters
    ----------
    a, K, T : float
    d : int, optional

    Returns
    -------
    ndarray of complex
        ``d + 2`` poles, largest magnitude first.

    Examples
    --------
    >>> p = discrete_poles(2.0, 0.5, 0.1, d=0)
    >>> bool(np.all(np.abs(p) < 1))
    True
    """
    T, d = _check_discrete(T, d)
    num, den = _zoh_unit_plant(float(a), T)
    char = np.polyadd(np.concatenate([den, np.zeros(d)]), float(K) * num)
    poles = np.roots(char).astype(complex)
    return poles[np.argsort(-np.abs(poles), kind="stable")]


def spectral_radius(a, K, T, d=0):
    """Return the largest pole magnitude of the sampled closed loop (below 1 means stable).

    Parameters
    ----------
    a, K, T : float
    d : int, optional

    Returns
    -------
    float

    Examples
    --------
    >>> bool(spectral_radius(2.0, 0.5, 0.1) < 1.0)
    True
    """
    return float(np.max(np.abs(discrete_poles(a, K, T, d))))


def _radius_of_gain(a, T, d):
    """Return ``K -> spectral_radius(a, K, T, d)`` for a bisection: the same companion matrix as ``np.roots``.

    The polynomial ``z^d den(z) + K num(z)`` is assembled once; each call fills the companion matrix's
    first row and takes its eigenvalues, as ``np.roots`` does, without the per-call argument handling
    (half the time of :func:`spectral_radius` in a 45-step bisection).
    """
    num, den = _zoh_unit_plant(float(a), float(T))
    base = np.concatenate([den, np.zeros(int(d))])
    padded = np.concatenate([np.zeros(base.size - num.size), num])
    shift = np.diag(np.ones(base.size - 2), -1)

    def radius(K):
        p = base + K * padded
        if p[0] == 0.0 or p[-1] == 0.0:   # np.roots would trim these zeros: let it
            return float(np.max(np.abs(np.roots(p))))
        companion = shift.copy()
        companion[0, :] = -p[1:] / p[0]
        return float(np.max(np.abs(np.linalg.eigvals(companion))))

    return radius


def largest_stable_gain(a, T, d=0, rtol=1e-10):
    """Return the gain ``K`` at which the sampled loop with ``d`` samples of delay loses stability.

    The loop is stable for ``0 < K < K_max``: the gain is bracketed by doubling and then bisected on
    the sign of ``spectral_radius - 1``.

    Parameters
    ----------
    a : float
        ``B/J`` [1/s], positive.
    T : float
        Sampling period [s].
    d : int, optional
        Delay in samples.
    rtol : float, optional
        Relative width of the final bracket.

    Returns
    -------
    float
        ``K_max`` [1/s^2].

    Examples
    --------
    >>> k0 = largest_stable_gain(2.0, 0.1, d=0)
    >>> k1 = largest_stable_gain(2.0, 0.1, d=1)
    >>> bool(k1 < k0)                 # one more sample of delay lowers the usable gain
    True
    """
    a = float(a)
    T, d = _check_discrete(T, d)
    if not a > 0:
        raise ValueError(f"expected a > 0 (stable plant mode); got a={a}")
    radius = _radius_of_gain(a, T, d)
    lo = 1e-9
    if radius(lo) >= 1.0:
        raise RuntimeError(f"the sampled loop is unstable even at K={lo}; no stable gain exists")
    hi = 1.0
    while radius(hi) < 1.0:
        lo, hi = hi, 2.0 * hi
        if hi > 1e12:
            raise RuntimeError("the sampled loop stays stable for every gain tried (up to 1e12)")
    while hi - lo > rtol * hi:
        mid = 0.5 * (lo + hi)
        if radius(mid) < 1.0:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def unit_circle_crossing_gains(a, T, d=0, samples=20001):
    """Return the positive gains at which a closed-loop pole lies on the unit circle (root-locus crossings).

    With the sampled plant ``K n(z)/m(z)`` the poles solve ``z^d m(z) + K n(z) = 0``, so on
    ``z = e^{j theta}`` the gain is ``K(theta) = -e^{j d theta} m(e^{j theta}) / n(e^{j theta})``.
    A crossing is a ``theta`` in ``(0, pi]`` where ``K(theta)`` is real and positive; the sign changes
    of its imaginary part are refined with Brent's method.

    Parameters
    ----------
    a, T : float
    d : int, optional
    samples : int, optional
        Grid size on ``(0, pi]`` for bracketing.

    Returns
    -------
    ndarray of float
        Crossing gains, increasing; the first is the largest stable gain.

    Examples
    --------
    >>> k = unit_circle_crossing_gains(2.0, 0.1, d=0)
    >>> bool(abs(k[0] - largest_stable_gain(2.0, 0.1, d=0)) < 1e-6 * k[0])
    True
    """
    T, d = _check_discrete(T, d)
    num, den = _zoh_unit_plant(float(a), T)

    def gain(theta):
        z = np.exp(1j * np.asarray(theta))
        return -(z ** d) * np.polyval(den, z) / np.polyval(num, z)

    theta = np.linspace(1e-6, np.pi, samples)
    k = gain(theta)
    found = []
    for i in np.nonzero(np.sign(k.imag[:-1]) != np.sign(k.imag[1:]))[0]:
        t = optimize.brentq(lambda x: gain(x).imag, theta[i], theta[i + 1], xtol=1e-14)
        val = gain(t)
        # A sign change through a pole of K(theta) is not a crossing: require a finite, real value.
        if val.real > 0 and abs(val.imag) <= 1e-8 * abs(val):
            found.append(val.real)
    if abs(k[-1].imag) <= 1e-9 * abs(k[-1]) and k[-1].real > 0:   # z = -1 exactly
        found.append(k[-1].real)
    return np.array(sorted(found))
