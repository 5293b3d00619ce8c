# latency.py - the direct-drive loop with a computational delay, continuous and sampled
"""The direct-drive arm loop K/(s(s+a)) with a pure delay, its Padé models and its sampled version.

The continuous loop with a delay ``t0`` has the characteristic quasi-polynomial

    f(s) = s^2 + a s + K exp(-s t0),

which has infinitely many roots once ``t0 > 0``. :func:`delay_roots` finds the rightmost ones on
``f`` itself (Lambert-W and Padé estimates only seed Newton's method) and proves with the argument
principle that none was skipped. :func:`critical_delay` gives the delay at which the loop reaches
the edge of stability in closed form. The sampled loop (zero-order hold, period ``T``, ``d`` samples of
delay) is built with python-control; :func:`largest_stable_gain` bisects on its spectral radius and
:func:`unit_circle_crossing_gains` finds the same gain from the root-locus crossing of ``|z| = 1``.
"""
from __future__ import annotations

import functools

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
    "delayed_step_response",
    "open_loop",
    "delayed_open_loop_frd",
    "pade_delay",
    "pade_closed_loop",
    "pade_roots",
    "pade_error",
    "pade_order_for_accuracy",
    "alias_frequency",
    "discrete_open_loop",
    "discrete_closed_loop",
    "discrete_poles",
    "spectral_radius",
    "largest_stable_gain",
    "unit_circle_crossing_gains",
]


# ---------------------------------------------------------------------------------------------
# The quasi-polynomial and its roots
# ---------------------------------------------------------------------------------------------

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
    with np.errstate(all="ignore"):
        for _ in range(iterations):
            step = delay_characteristic(s, a, K, t0) / delay_characteristic_derivative(s, a, K, t0)
            step[~np.isfinite(step)] = 0.0
            s = s - step
            if np.all(np.abs(step) <= 1e-15 * (1.0 + np.abs(s))):
                break
        # Converged means the residual is tiny compared with the size of the terms that cancel.
        scale = np.abs(s) ** 2 + abs(a) * np.abs(s) + abs(K) * np.abs(np.exp(-s * t0))
        resid = np.abs(delay_characteristic(s, a, K, t0))
    ok = np.isfinite(s) & np.isfinite(resid) & (resid <= 1e-10 * scale)
    return s[ok]


def _unique_conjugate_closed(roots, tol=1e-8):
    """Merge duplicates, make conjugate pairs exact, and sort rightmost first (upper half first)."""
    kept = []
    for r in roots:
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


def delayed_step_response(a, K, t0, t_end, dt=0.01, r=1.0):
    """Integrate the delayed loop ``x'' + a x' = K e(t - t0)``, ``e = r - x``, after a step of ``r`` at ``t = 0``.

    The arm starts at rest. Fourth-order Runge-Kutta with a fixed step; the delayed error between
    stored samples comes from cubic Hermite interpolation of ``x`` and ``x'``, so the scheme keeps
    fourth-order accuracy. The step is shortened so that a whole number of steps spans ``t0``;
    the time grid ends at the first step at or after ``t_end``.

    Parameters
    ----------
    a, K : float
        As in :func:`delay_characteristic`.
    t0 : float
        Delay [s], ``>= 0``.
    t_end : float
        Duration [s].
    dt : float, optional
        Largest integration step [s].
    r : float, optional
        Height of the reference step [rad].

    Returns
    -------
    t : ndarray
        Times [s].
    x : ndarray
        Arm angle [rad].

    Examples
    --------
    >>> t, x = delayed_step_response(2.0, 0.5, 1.0, 2.0)
    >>> bool(np.all(x[t <= 1.0 + 1e-12] == 0.0) and x[-1] > 0.0)   # nothing moves before the delay has passed
    True
    """
    a, K, t0 = _check_loop(a, K, t0)
    if t0 > 0:
        # A whole number of steps per delay puts the delayed reference jump on a step boundary.
        dt = t0 / np.ceil(t0 / float(dt))
    steps = int(np.ceil(float(t_end) / dt - 1e-9))
    t = np.arange(steps + 1) * dt
    x = np.zeros(steps + 1)
    v = np.zeros(steps + 1)

    def delayed_error(tq, left):
        # The delayed reference jumps at tq = 0; a stage ending a step there takes the value before the jump.
        if tq < -1e-9 * dt or (left and tq <= 1e-9 * dt):
            return 0.0                      # the reference step has not happened yet, the arm is at rest
        tq = max(tq, 0.0)
        k = min(int(tq / dt), steps - 1)
        h = tq / dt - k
        h00, h10, h01, h11 = 2*h**3 - 3*h**2 + 1, h**3 - 2*h**2 + h, -2*h**3 + 3*h**2, h**3 - h**2
        xq = h00 * x[k] + h10 * dt * v[k] + h01 * x[k + 1] + h11 * dt * v[k + 1]
        return r - xq

    def accel(tq, xq, vq, left=False):
        e = (r - xq) if t0 == 0.0 else delayed_error(tq - t0, left)
        return K * e - a * vq

    for i in range(steps):
        ti, xi, vi = t[i], x[i], v[i]
        k1x, k1v = vi, accel(ti, xi, vi)
        k2x, k2v = vi + 0.5 * dt * k1v, accel(ti + 0.5 * dt, xi + 0.5 * dt * k1x, vi + 0.5 * dt * k1v)
        k3x, k3v = vi + 0.5 * dt * k2v, accel(ti + 0.5 * dt, xi + 0.5 * dt * k2x, vi + 0.5 * dt * k2v)
        k4x, k4v = vi + dt * k3v, accel(ti + dt, xi + dt * k3x, vi + dt * k3v, left=True)
        x[i + 1] = xi + dt / 6.0 * (k1x + 2 * k2x + 2 * k3x + k4x)
        v[i + 1] = vi + dt / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v)
    return t, x


# ---------------------------------------------------------------------------------------------
# Frequency domain and Padé models
# ---------------------------------------------------------------------------------------------

def open_loop(a, K):
    """Return the undelayed open loop ``K / (s (s + a))`` as a ``control.TransferFunction``.

    Parameters
    ----------
    a : float
        ``B/J`` [1/s].
    K : float
        ``A/J`` [1/s^2].

    Returns
    -------
    control.TransferFunction
        Continuous time.

    Examples
    --------
    >>> open_loop(2.0, 0.5).poles().real.tolist()
    [-2.0, 0.0]
    """
    return ct.tf([float(K)], [1.0, float(a), 0.0])


def delayed_open_loop_frd(a, K, t0, omega):
    """Return the exact frequency response of ``K e^{-j w t0} / (j w (j w + a))`` as a ``control.FRD``.

    python-control has no exact delay element; on a frequency grid the delay is the factor
    ``exp(-j w t0)``, so margins of the true delayed loop can be read with ``control.margin``.

    Parameters
    ----------
    a, K, t0 : float
    omega : array_like
        Frequencies [rad/s], positive and increasing.

    Returns
    -------
    control.FrequencyResponseData

    Examples
    --------
    >>> w = np.logspace(-2, 1, 200)
    >>> gm, pm, wg, wp = ct.margin(delayed_open_loop_frd(2.0, 0.5, 0.0, w))
    >>> bool(abs(pm - 82.9) < 0.1)
    True
    """
    omega = np.asarray(omega, dtype=float)
    jw = 1j * omega
    response = K * np.exp(-jw * t0) / (jw * (jw + a))
    return ct.frd(response, omega)


def pade_delay(t0, order):
    """Return the Padé approximation of ``exp(-s t0)`` of the given order as a ``control.TransferFunction``.

    Parameters
    ----------
    t0 : float
        Delay [s].
    order : int
        Degree of numerator and denominator (``control.pade``).

    Returns
    -------
    control.TransferFunction

    Examples
    --------
    >>> P = pade_delay(1.0, 2)
    >>> bool(abs(abs(P(1j)) - 1.0) < 1e-12)     # all-pass: unit magnitude at every frequency
    True
    """
    num, den = ct.pade(float(t0), int(order))
    return ct.tf(num, den)


def pade_closed_loop(a, K, t0, order):
    """Return the closed loop ``G P / (1 + G P)`` with ``G = K/(s(s+a))`` and ``P`` the Padé delay.

    Parameters
    ----------
    a, K, t0 : float
        As in :func:`delay_characteristic`.
    order : int
        Padé order.

    Returns
    -------
    control.TransferFunction
        ``order + 2`` poles.

    Examples
    --------
    >>> pade_closed_loop(2.0, 0.5, 1.0, 3).poles().size
    5
    """
    return ct.feedback(open_loop(a, K) * pade_delay(t0, order), 1)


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


def pade_error(t0, order, omega):
    """Return ``|exp(-j w t0) - P(j w)|`` on a frequency grid: how far the Padé model is from the delay.

    Both have unit magnitude; the error is the phase mismatch ``2 |sin(dphi/2)|``.

    Parameters
    ----------
    t0 : float
    order : int
    omega : array_like
        Frequencies [rad/s].

    Returns
    -------
    ndarray of float

    Examples
    --------
    >>> e = pade_error(1.0, 3, [0.1, 1.0, 10.0])
    >>> bool(e[0] < 1e-8 and e[2] > 0.5)
    True
    """
    omega = np.asarray(omega, dtype=float)
    num, den = ct.pade(float(t0), int(order))
    jw = 1j * omega
    approx = np.polyval(num, jw) / np.polyval(den, jw)
    return np.abs(np.exp(-jw * t0) - approx)


def pade_order_for_accuracy(a, K, t0, tol, max_order=20):
    """Return the smallest Padé order whose rightmost closed-loop root is within ``tol`` of the true one.

    Parameters
    ----------
    a, K, t0 : float
    tol : float
        Allowed distance ``|s_pade - s_true|`` between the rightmost roots [1/s].
    max_order : int, optional

    Returns
    -------
    int

    Examples
    --------
    >>> pade_order_for_accuracy(2.0, 0.5, 0.0, 1e-9)
    1
    """
    true = delay_roots(a, K, t0, n=1)[0]
    for order in range(1, int(max_order) + 1):
        approx = pade_roots(a, K, t0, order)
        # The Padé root nearest to the true rightmost one (the model may add spurious roots).
        if np.min(np.abs(approx - true)) <= tol:
            return order
    raise RuntimeError(f"no Padé order up to {max_order} reaches tol={tol} for a={a}, K={K}, t0={t0}")


# ---------------------------------------------------------------------------------------------
# Sampling and the z-domain
# ---------------------------------------------------------------------------------------------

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
    """Numerator and denominator of the ZOH-sampled ``1/(s(s+a))`` (the loop gain scales the numerator)."""
    plant = ct.sample_system(open_loop(a, 1.0), T, method="zoh")
    num = np.atleast_1d(np.squeeze(plant.num[0][0])).astype(float)
    den = np.atleast_1d(np.squeeze(plant.den[0][0])).astype(float)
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

    The plant is sampled with a zero-order hold (``control.sample_system``, method ``"zoh"``); the
    computation delay of ``d`` periods is the factor ``z^-d``.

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
    plant = ct.sample_system(open_loop(a, K), T, method="zoh")
    delay = ct.tf([1.0], [1.0] + [0.0] * d, T)
    return plant * delay


def discrete_closed_loop(a, K, T, d=0):
    """Return the sampled closed loop ``L / (1 + L)`` with ``L`` from :func:`discrete_open_loop`.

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
    return ct.feedback(discrete_open_loop(a, K, T, d), 1)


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
    lo = 1e-9
    if spectral_radius(a, lo, T, d) >= 1.0:
        raise RuntimeError(f"the sampled loop is unstable even at K={lo}; no stable gain exists")
    hi = 1.0
    while spectral_radius(a, hi, T, d) < 1.0:
        lo, hi = hi, 2.0 * hi
        if hi > 1e12:
            raise RuntimeError("the sampled loop stays stable for every gain tried (up to 1e12)")
    while hi - lo > rtol * hi:
        mid = 0.5 * (lo + hi)
        if spectral_radius(a, mid, T, d) < 1.0:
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
