"""Roots of the delayed loop's quasi-polynomial ``f(s) = s^2 + a s + K exp(-s t0)``.

Lambert-W and Padé estimates seed Newton's method on ``f`` itself; the argument principle
(:func:`count_roots_in_box`) proves that no root was skipped. :func:`critical_delay` and
:func:`critical_gain` give the edge of stability in closed form.
"""
from __future__ import annotations

import numpy as np
import control as ct
from scipy import optimize, special

__all__ = [
    "delay_characteristic",
    "delay_characteristic_derivative",
    "delay_roots",
    "count_roots_in_box",
    "rightmost_root_real_part",
    "critical_delay",
    "critical_delay_by_tracking",
    "critical_gain",
    "real_root_merge",
    "pade_roots",
]


def _check_loop(a, K, t0=0.0):
    a, K, t0 = float(a), float(K), float(t0)
    if not np.isfinite([a, K, t0]).all():
        raise ValueError(f"expected finite a, K, t0; got a={a!r}, K={K!r}, t0={t0!r}")
    if K == 0.0:
        raise ValueError("expected a nonzero loop gain K; got K=0 (the loop is then open)")
    if t0 < 0.0:
        raise ValueError(f"expected a delay t0 >= 0 (a delay cannot run ahead of time); got t0={t0!r}")
    return a, K, t0


def delay_characteristic(s, a, K, t0):
    """Evaluate the characteristic quasi-polynomial ``f(s) = s^2 + a s + K exp(-s t0)``.

    Parameters
    ----------
    s : complex or array_like
        Points of the complex plane (real ``s`` gives the curve of the notes' Figure 6.9).
    a : float
        Damping over inertia, ``B/J`` [1/s].
    K : float
        Amplifier gain over inertia, ``A/J`` [1/s^2].
    t0 : float
        Pure delay in the loop [s].

    Returns
    -------
    ndarray or scalar
        ``f(s)``, real where ``s`` is real.

    Examples
    --------
    >>> float(delay_characteristic(0.0, 2.0, 0.5, 1.0))
    0.5
    """
    s = np.asarray(s)
    return s * s + a * s + K * np.exp(-s * t0)


def delay_characteristic_derivative(s, a, K, t0):
    """Evaluate ``f'(s) = 2 s + a - K t0 exp(-s t0)``, the derivative of :func:`delay_characteristic`.

    Parameters
    ----------
    s : complex or array_like
    a, K, t0 : float
        As in :func:`delay_characteristic`.

    Returns
    -------
    ndarray or scalar

    Examples
    --------
    >>> float(delay_characteristic_derivative(0.0, 2.0, 0.5, 1.0))
    1.5
    """
    s = np.asarray(s)
    return 2.0 * s + a - K * t0 * np.exp(-s * t0)


def _newton(seeds, a, K, t0, iterations=60):
    """Vectorised Newton iteration on f; returns the points it converged to."""
    s = np.asarray(seeds, dtype=complex).copy()
    live = np.arange(s.size)   # the points still moving: a converged one is left where it stopped
    with np.errstate(all="ignore"):
        for _ in range(iterations):
            x = s[live]
            e = K * np.exp(-x * t0)   # one exponential serves f and f'
            step = (x * x + a * x + e) / (2.0 * x + a - t0 * e)
            step[~np.isfinite(step)] = 0.0
            x = x - step
            s[live] = x
            live = live[np.abs(step) > 1e-15 * (1.0 + np.abs(x))]
            if not live.size:
                break
        # Converged means the residual is tiny compared with the size of the terms that cancel.
        scale = np.abs(s) ** 2 + abs(a) * np.abs(s) + abs(K) * np.abs(np.exp(-s * t0))
        resid = np.abs(delay_characteristic(s, a, K, t0))
    ok = np.isfinite(s) & np.isfinite(resid) & (resid <= 1e-10 * scale)
    return s[ok]


def _unique_conjugate_closed(roots, tol=1e-8):
    """Merge duplicates, make conjugate pairs exact, and sort rightmost first (upper half first)."""
    kept = []
    for r in np.asarray(roots, dtype=complex).tolist():   # Python complex: about half the time of numpy scalars
        if abs(r.imag) <= tol * (1.0 + abs(r)):
            r = complex(r.real, 0.0)
        elif r.imag < 0:
            r = r.conjugate()
        if not any(abs(r - q) <= tol * (1.0 + abs(q)) for q in kept):
            kept.append(r)
    out = []
    for r in kept:
        out.append(r)
        if r.imag != 0.0:
            out.append(r.conjugate())
    out = np.array(out, dtype=complex)
    order = np.lexsort((-out.imag, -out.real))
    return out[order]


def _lambertw_from_log(log_z, k):
    """Branch ``k`` of Lambert W at ``z = exp(log_z)``; for huge ``|z|`` solve ``w + log w = log z + 2 pi i k``."""
    if log_z.real < 600.0:
        return complex(special.lambertw(np.exp(log_z), k))
    w = log_z + 2j * np.pi * k
    for _ in range(60):
        w = log_z + 2j * np.pi * k - np.log(w)
    return complex(w)


def _lambert_seeds(a, K, t0, branches):
    """Estimates of the roots from the Lambert W function, for both ends of the root chain.

    Far from the origin: with ``u = s + a/2`` the equation reads ``u^2 - a^2/4 + K e^{a t0/2} e^{-u t0} = 0``;
    dropping ``a^2/4`` (small next to ``u^2``) leaves ``u = +-j sqrt(C) e^{-u t0/2}`` with
    ``C = K e^{a t0/2}``, whose solutions are ``u = (2/t0) W_k(+-j sqrt(C) t0/2)``.
    Near the origin (long delays, ``|s| << a``): dropping ``s^2`` leaves ``a s = -K e^{-s t0}``, so
    ``s = W_k(-K t0/a) / t0``.
    """
    seeds = []
    # log of j sqrt(C) t0/2, kept in logarithms so that long delays cannot overflow
    log_mag = 0.5 * np.log(abs(K)) + a * t0 / 4.0 + np.log(t0 / 2.0)
    phase_k = 0.0 if K > 0 else np.pi / 2.0
    for sign in (1.0, -1.0):
        log_z = complex(log_mag, sign * (np.pi / 2.0 + phase_k))
        for k in range(-branches, branches + 1):
            seeds.append(2.0 / t0 * _lambertw_from_log(log_z, k) - a / 2.0)
    if a != 0.0:
        arg = -K * t0 / a
        for k in range(-branches, branches + 1):
            seeds.append(complex(special.lambertw(arg, k)) / t0)
    return [z for z in seeds if np.isfinite(z)]


def _edge_phase_change(f, p, q, t0, start_points=512, max_points=2 ** 20, max_step=0.3):
    """Change of arg f along the segment p -> q, refined where the phase moves by ``max_step`` or more.

    The exponential ``e^{-s t0}`` turns by ``|ds| t0`` radians between samples; the first grid keeps that
    below 0.25 rad, since a coarser grid could alias a full turn into a small apparent step.
    """
    n0 = max(start_points, int(np.ceil(abs(q - p) * t0 / 0.25)))
    if n0 > max_points:
        raise RuntimeError("the contour cannot be sampled finely enough (box too large for the delay?); "
                           "the count would be unreliable")
    t = np.linspace(0.0, 1.0, n0 + 1)
    values = f(p + (q - p) * t)
    while True:
        if np.any(values == 0) or not np.all(np.isfinite(values)):
            raise ValueError("a root lies on the counting contour; move the box edge")
        dphi = np.angle(values[1:] / values[:-1])
        coarse = np.abs(dphi) >= max_step
        if not coarse.any():
            return float(np.sum(dphi))
        widths = np.diff(t)[coarse]
        if t.size > max_points or np.min(widths) < 1e-13:
            raise RuntimeError("the contour cannot be sampled finely enough (box too large for the delay?); "
                               "the count would be unreliable")
        # Halve only the intervals where the phase moved too much.
        t_mid = 0.5 * (t[:-1] + t[1:])[coarse]
        t = np.concatenate([t, t_mid])
        values = np.concatenate([values, f(p + (q - p) * t_mid)])
        order = np.argsort(t, kind="stable")
        t, values = t[order], values[order]


def _contour_phase_change(f, corners, t0):
    """Total change of arg f around a closed polygon."""
    return sum(_edge_phase_change(f, p, q, t0) for p, q in zip(corners, corners[1:] + corners[:1]))


def count_roots_in_box(a, K, t0, re_min, re_max, im_max):
    """Count the roots of f in the box ``re_min < Re s < re_max``, ``|Im s| < im_max`` (argument principle).

    Parameters
    ----------
    a, K, t0 : float
        As in :func:`delay_characteristic`.
    re_min, re_max, im_max : float
        The box; no root may lie on its edge.

    Returns
    -------
    int
        The winding number of ``f`` around the box's boundary, i.e. the number of roots inside.

    Examples
    --------
    >>> count_roots_in_box(2.0, 0.5, 0.0, -3.0, 1.0, 1.0)   # s^2 + 2 s + 0.5 has two real roots
    2
    """
    corners = [complex(re_min, -im_max), complex(re_max, -im_max),
               complex(re_max, im_max), complex(re_min, im_max)]
    change = _contour_phase_change(lambda s: delay_characteristic(s, a, K, t0), corners, float(t0))
    return int(round(change / (2.0 * np.pi)))


def _right_bound(a, K):
    # For sigma >= max(0, -a): sigma (sigma + a) <= |s||s + a| = |K| e^{-sigma t0} <= |K|.
    return max(0.0, -a, (-a + np.sqrt(a * a + 4.0 * abs(K))) / 2.0) + 0.5


def delay_roots(a, K, t0, n=3, verify=True):
    """Return the ``n`` rightmost roots of ``s^2 + a s + K exp(-s t0)``.

    The roots are computed on the exact quasi-polynomial: Lambert-W estimates and the roots of Padé
    models only seed a Newton iteration on ``f`` itself. With ``verify`` the argument principle then
    counts the roots in a box that must hold every root to the right of the returned ones
    (``|Im s| <= sqrt(|K|) exp(-Re s t0 / 2)`` bounds every root), and the search widens until the
    count and the roots found agree, so no root is skipped.

    Parameters
    ----------
    a : float
        Damping over inertia ``B/J`` [1/s].
    K : float
        Loop gain ``A/J`` [1/s^2], nonzero.
    t0 : float
        Delay [s], ``>= 0``. Without delay there are only two roots.
    n : int, optional
        How many roots to return (default 3).
    verify : bool, optional
        Count the roots with the argument principle (default True).

    Returns
    -------
    ndarray of complex, shape (min(n, number of roots),)
        Rightmost first; a complex pair appears upper member first.

    Raises
    ------
    RuntimeError
        If the count and the roots found cannot be reconciled.

    Examples
    --------
    >>> r = delay_roots(2.0, 0.5, 0.0, n=2)
    >>> [round(float(x.real), 4) for x in r]
    [-0.2929, -1.7071]
    >>> r = delay_roots(2.0, 0.5, 1.0, n=3)
    >>> bool(np.all(np.abs(delay_characteristic(r, 2.0, 0.5, 1.0)) < 1e-9))
    True
    """
    a, K, t0 = _check_loop(a, K, t0)
    n = int(n)
    if n < 1:
        raise ValueError(f"expected n >= 1 roots; got n={n}")
    if t0 == 0.0:
        return _unique_conjugate_closed(np.roots([1.0, a, K]).astype(complex))[:n]

    seeds = list(np.roots([1.0, a, K]).astype(complex))
    for order in (1, 2, 4, 6):
        seeds.extend(pade_roots(a, K, t0, order))
    branches = n + 4
    seeds.extend(_lambert_seeds(a, K, t0, branches))
    roots = _unique_conjugate_closed(_newton(seeds, a, K, t0))
    if not verify:
        return roots[:n]

    re_max = _right_bound(a, K)
    for attempt in range(6):
        if len(roots) > n:
            # Put the left edge of the box in a gap between root real parts, left of the n-th root.
            re = roots.real
            k = n
            while k < len(roots) and re[k - 1] - re[k] <= 1e-6 * (1.0 + abs(re[k])):
                k += 1
            if k < len(roots):
                re_min = 0.5 * (re[k - 1] + re[k])
                im_max = 1.05 * np.sqrt(abs(K)) * np.exp(-re_min * t0 / 2.0) + 1.0
                counted = count_roots_in_box(a, K, t0, re_min, re_max, im_max)
                if counted == k:
                    return roots[:n]
                # Some root was missed: seed a grid over the box and try again.
                gx = np.linspace(re_min, re_max, 12 * (attempt + 1))
                gy = np.linspace(0.0, im_max, 40 * (attempt + 1))
                grid = (gx[:, None] + 1j * gy[None, :]).ravel()
                roots = _unique_conjugate_closed(np.concatenate([roots, _newton(grid, a, K, t0)]))
                continue
        branches *= 2
        roots = _unique_conjugate_closed(
            np.concatenate([roots, _newton(_lambert_seeds(a, K, t0, branches), a, K, t0)]))
    raise RuntimeError(f"could not certify the {n} rightmost roots for a={a}, K={K}, t0={t0}")


def rightmost_root_real_part(a, K, t0):
    """Return the largest real part of the roots of ``f`` (the loop's decay rate, negated).

    Parameters
    ----------
    a, K, t0 : float
        As in :func:`delay_characteristic`.

    Returns
    -------
    float
        Negative while the delayed loop is stable.

    Examples
    --------
    >>> round(rightmost_root_real_part(2.0, 0.5, 0.0), 4)
    -0.2929
    """
    return float(delay_roots(a, K, t0, n=1)[0].real)


def critical_delay(a, K):
    """Return the smallest delay that puts the loop ``K e^{-s t0}/(s(s+a))`` on the edge of stability.

    The open loop has unit gain at ``w_c^2 = (sqrt(a^4 + 4 K^2) - a^2)/2``, where its phase is
    ``-pi/2 - atan(w_c/a)``. A delay adds ``-w t0`` of phase, so it closes the phase margin
    ``PM = pi/2 - atan(w_c/a)`` at ``t0 = PM / w_c``; the rightmost roots then sit at ``+-j w_c``.

    Parameters
    ----------
    a : float
        ``B/J`` [1/s], positive (the undelayed loop must be stable).
    K : float
        ``A/J`` [1/s^2], positive.

    Returns
    -------
    t_crit : float
        Critical delay [s].
    omega_c : float
        Gain-crossover frequency, the frequency of the oscillation at ``t_crit`` [rad/s].

    Examples
    --------
    >>> t, w = critical_delay(2.0, 0.5)
    >>> round(t, 4), round(w, 4)
    (5.8339, 0.2481)
    """
    a, K = float(a), float(K)
    if not (a > 0 and K > 0):
        raise ValueError(f"expected a > 0 and K > 0 (a stable undelayed loop); got a={a}, K={K}")
    omega_c = np.sqrt((np.sqrt(a ** 4 + 4.0 * K ** 2) - a ** 2) / 2.0)
    phase_margin = np.pi / 2.0 - np.arctan(omega_c / a)
    return float(phase_margin / omega_c), float(omega_c)


def critical_delay_by_tracking(a, K, t_max=None):
    """Find the critical delay as the delay where the rightmost root crosses the imaginary axis.

    A second method, independent of the phase-margin formula: the sign change of
    :func:`rightmost_root_real_part` is bracketed on a coarse grid of delays and refined with Brent's
    method.

    Parameters
    ----------
    a, K : float
        As in :func:`critical_delay`.
    t_max : float, optional
        Largest delay searched [s]; by default ``50 / sqrt(K) + 50 / a``.

    Returns
    -------
    float
        The delay [s] at which the rightmost root's real part is zero.

    Examples
    --------
    >>> round(critical_delay_by_tracking(2.0, 0.5), 4)
    5.8339
    """
    a, K = float(a), float(K)
    if not (a > 0 and K > 0):
        raise ValueError(f"expected a > 0 and K > 0 (a stable undelayed loop); got a={a}, K={K}")
    t_max = 50.0 / np.sqrt(K) + 50.0 / a if t_max is None else float(t_max)
    grid = np.geomspace(1e-3, t_max, 60)
    prev_t, prev_v = 0.0, rightmost_root_real_part(a, K, 0.0)
    for t in grid:
        v = rightmost_root_real_part(a, K, t)
        if v >= 0.0 > prev_v:
            return float(optimize.brentq(lambda x: rightmost_root_real_part(a, K, x), prev_t, t, xtol=1e-12))
        prev_t, prev_v = t, v
    raise RuntimeError(f"no crossing of the imaginary axis for delays up to {t_max} s")


def critical_gain(a, t0):
    """Return the largest loop gain ``K`` for which the loop with delay ``t0`` stays stable.

    The inverse of :func:`critical_delay`: its delay falls monotonically as ``K`` grows, so the gain
    with ``critical_delay(a, K) = t0`` is found with Brent's method on a bracket widened by factors of 10.

    Parameters
    ----------
    a : float
        ``B/J`` [1/s], positive.
    t0 : float
        Delay [s], positive.

    Returns
    -------
    float
        ``K`` [1/s^2].

    Examples
    --------
    >>> K = critical_gain(2.0, 1.0)
    >>> round(critical_delay(2.0, K)[0], 12)
    1.0
    """
    a, t0 = float(a), float(t0)
    if not (a > 0 and t0 > 0):
        raise ValueError(f"expected a > 0 and t0 > 0; got a={a}, t0={t0}")
    lo, hi = 1.0, 1.0
    while critical_delay(a, lo)[0] < t0:
        lo /= 10.0
    while critical_delay(a, hi)[0] > t0:
        hi *= 10.0
    return float(optimize.brentq(lambda k: critical_delay(a, k)[0] - t0, lo, hi, xtol=1e-14, rtol=1e-13))


def real_root_merge(a, K):
    """Return the delay at which the two real roots of the delayed loop meet, and where they meet.

    A double real root ``sigma`` satisfies ``f(sigma) = 0`` and ``f'(sigma) = 0``. Eliminating
    ``K e^{-sigma t0} = -sigma (sigma + a)`` gives ``t0 = -(2 sigma + a)/(sigma (sigma + a))``, with
    ``sigma`` in ``(-a/2, 0)``; the remaining scalar equation is solved with Brent's method. Beyond
    this delay the two real roots leave the real axis as a complex pair.

    Parameters
    ----------
    a, K : float
        Positive, with ``a^2 > 4 K`` (two real roots without delay).

    Returns
    -------
    t0 : float
        Delay at which the roots merge [s].
    sigma : float
        The double root [1/s].

    Examples
    --------
    >>> t, s = real_root_merge(2.0, 0.5)
    >>> bool(abs(delay_characteristic(s, 2.0, 0.5, t)) < 1e-12)
    True
    """
    a, K = float(a), float(K)
    if not (a > 0 and K > 0 and a * a > 4.0 * K):
        raise ValueError(f"expected a > 0, K > 0 and a^2 > 4K (two real roots); got a={a}, K={K}")

    def delay(sig):
        return -(2.0 * sig + a) / (sig * (sig + a))

    def residual(sig):
        return np.log(K) - sig * delay(sig) - np.log(-sig * (sig + a))

    eps = 1e-12 * a
    sigma = optimize.brentq(residual, -a / 2.0 + eps, -eps, xtol=1e-15)
    return float(delay(sigma)), float(sigma)


def pade_roots(a, K, t0, order):
    """Return the roots of ``s(s+a) den_P(s) + K num_P(s)``: the Padé model's closed-loop poles.

    Parameters
    ----------
    a, K, t0 : float
    order : int
        Padé order (numerator and denominator degree).

    Returns
    -------
    ndarray of complex
        ``order + 2`` roots, rightmost first.

    Examples
    --------
    >>> r = pade_roots(2.0, 0.5, 0.0, 2)
    >>> [round(float(x.real), 4) for x in r[:2]]
    [-0.2929, -1.7071]
    """
    num, den = ct.pade(float(t0), int(order))
    poly = np.polyadd(np.polymul([1.0, float(a), 0.0], den), float(K) * np.asarray(num, dtype=float))
    roots = np.roots(poly).astype(complex)
    order_idx = np.lexsort((-roots.imag, -roots.real))
    return roots[order_idx]
