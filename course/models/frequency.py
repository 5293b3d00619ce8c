# course/models/frequency.py - frequency response of rational loops, margins, sensitivity and lead/lag design
"""Frequency responses of loops ``num/den`` (optionally with a pure delay), their margins and compensators.

Everything here works from the complex numbers ``L(j w)`` themselves, evaluated with ``numpy.polyval``:
margins are read off frequency-response arrays (:func:`margins_from_response`) or located accurately on
the exact response (:func:`loop_margins`, which refines the grid estimates with Brent's method). The
delay margin is the phase margin divided by the crossover frequency. python-control is used only by
the tests, as the independent reference (``control.margin``, ``control.stability_margins``).

Conventions: polynomials are coefficient lists, highest power of ``s`` first; frequencies in rad/s;
phases and phase margins in degrees; the phase margin of a crossover is ``angle(-L(j w_c))`` in
``(-180, 180]``, so a negative value means the Nyquist curve passes on the wrong side of -1.
"""
from __future__ import annotations

import cmath
import math
from typing import NamedTuple

import numpy as np
from scipy import linalg, optimize

from course.models.timeresp import TimeResponse

__all__ = [
    "Margins",
    "evaluate",
    "frequency_grid",
    "unwrapped_phase",
    "margins_from_response",
    "loop_margins",
    "delay_margin",
    "sensitivity",
    "complementary_sensitivity",
    "sensitivity_peak",
    "lead_parameters",
    "lead_design",
    "lag_compensator",
    "series",
    "delayed_step_response",
]


class Margins(NamedTuple):
    """Stability margins of a loop.

    Attributes
    ----------
    gain_margin : float
        Factor by which the gain may grow before the loop reaches -1 (``inf`` without a phase crossover).
    phase_margin : float
        ``angle(-L(j w_c))`` in degrees, the smallest over all gain crossovers (``inf`` without one).
    phase_crossover : float
        Frequency where the phase is -180 deg, at which the gain margin is read (rad/s; ``nan`` if none).
    gain_crossover : float
        Frequency where ``|L| = 1``, at which the phase margin is read (rad/s; ``nan`` if none).
    delay_margin : float
        Smallest extra delay that puts the Nyquist curve through -1: ``PM/w_c`` over all crossovers [s].

    Examples
    --------
    >>> m = Margins(2.0, 45.0, 1.0, 0.5, math.radians(45.0) / 0.5)
    >>> m.phase_margin, round(m.delay_margin, 4)
    (45.0, 1.5708)
    """

    gain_margin: float
    phase_margin: float
    phase_crossover: float
    gain_crossover: float
    delay_margin: float


def _poly(p, name):
    p = np.atleast_1d(np.asarray(p, dtype=float))
    if p.ndim != 1 or p.size == 0 or not np.all(np.isfinite(p)):
        raise ValueError(f"expected {name} as a finite 1-D list of coefficients, got {p!r}")
    nz = np.flatnonzero(p)
    if nz.size == 0:
        raise ValueError(f"{name} is the zero polynomial")
    return p[nz[0]:]


def evaluate(num, den, omega, delay=0.0):
    """Return ``L(j w) = num(j w)/den(j w) * exp(-j w delay)`` on a frequency grid.

    Parameters
    ----------
    num, den : array_like
        Numerator and denominator coefficients, highest power of ``s`` first.
    omega : float or array_like
        Frequencies [rad/s].
    delay : float, optional
        Pure delay [s] in the loop (default 0).

    Returns
    -------
    complex ndarray
        Same shape as ``omega``.

    Examples
    --------
    >>> complex(evaluate([0.5], [1, 2, 0], 1.0)).real      # 0.5/(j (j + 2)) = 0.5/(-1 + 2j)
    -0.1
    """
    num, den = _poly(num, "num"), _poly(den, "den")
    if not (math.isfinite(delay) and delay >= 0):
        raise ValueError(f"expected a finite delay >= 0, got {delay!r}")
    jw = 1j * np.asarray(omega, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.polyval(num, jw) / np.polyval(den, jw) * np.exp(-jw * delay)


def frequency_grid(num, den, points_per_decade=200, decades_beyond=3.0):
    """Return a logarithmic grid that spans every pole and zero frequency of ``num/den`` with room beyond.

    Parameters
    ----------
    num, den : array_like
        Coefficients, highest power first.
    points_per_decade : int, optional
    decades_beyond : float, optional
        Decades added below the slowest and above the fastest nonzero root.

    Returns
    -------
    ndarray
        Increasing frequencies [rad/s].

    Examples
    --------
    >>> w = frequency_grid([1], [1, 2, 0])
    >>> bool(w[0] < 2e-3 and w[-1] > 2e3)
    True
    """
    roots = np.concatenate([np.roots(_poly(num, "num")), np.roots(_poly(den, "den"))])
    mags = np.abs(roots[np.abs(roots) > 0])
    # the gain sets the crossover too: include |num/den| scale so a loop far from 1 rad/s is covered
    n, d = _poly(num, "num"), _poly(den, "den")
    scale = abs(n[0] / d[0]) ** (1.0 / max(1, d.size - n.size))
    mags = np.concatenate([mags, [scale, 1.0]])
    lo = math.log10(mags.min()) - decades_beyond
    hi = math.log10(mags.max()) + decades_beyond
    return np.logspace(lo, hi, int(math.ceil((hi - lo) * points_per_decade)) + 1)


def unwrapped_phase(response):
    """Return the phase of a frequency response in degrees, continuous along the grid.

    The first value is ``angle`` in ``(-180, 180]``; later values follow without jumps of 360 deg
    (``numpy.unwrap``), so the phase of ``1/(s(s+1)(s+2))`` runs from -90 down to -270 deg.

    Parameters
    ----------
    response : array_like of complex
        ``L(j w)`` on an increasing, fine enough grid.

    Returns
    -------
    ndarray
        Phase [deg].

    Examples
    --------
    >>> w = np.logspace(-4, 2, 600)
    >>> ph = unwrapped_phase(evaluate([1], [1, 3, 2, 0], w))
    >>> round(float(ph[0])), round(float(ph[-1]))
    (-90, -268)
    """
    return np.degrees(np.unwrap(np.angle(np.asarray(response, dtype=complex))))


def _pm(value):
    """Phase margin of one crossover: angle(-L) in degrees, in (-180, 180]."""
    pm = math.degrees(np.angle(-complex(value)))
    return 180.0 if pm == -180.0 else pm


def _bracket_crossings(omega, f):
    """Indices i where f changes sign between omega[i] and omega[i+1] (an exact zero counts once)."""
    f = np.asarray(f, dtype=float)
    ok = np.isfinite(f[:-1]) & np.isfinite(f[1:])
    return np.flatnonzero(ok & (((f[:-1] < 0) & (f[1:] >= 0)) | ((f[:-1] > 0) & (f[1:] <= 0))))


def _phase_crossings(phase):
    """Intervals i where the phase crosses -180 + 360 k, ordered by k then i (as :func:`_bracket_crossings`
    level after level, in one pass: a delayed loop's phase crosses hundreds of levels).

    A crossing of level ``L`` is ``phase[i] < L <= phase[i+1]`` or ``phase[i+1] <= L < phase[i]``; an
    unwrapped phase moves less than 360 deg between points, so each interval is tried against the level
    next to its lower end and the two beside it.
    """
    a, b = phase[:-1], phase[1:]
    ok = np.isfinite(a) & np.isfinite(b)
    lo = np.where(ok, np.minimum(a, b), 0.0)
    if np.any(ok & (np.abs(b - a) >= 360.0)):
        raise ValueError("expected an unwrapped phase (steps below 360 deg)")
    k0 = np.ceil((lo + 180.0) / 360.0)
    ks, idx = [], []
    for off in (-1.0, 0.0, 1.0):
        level = -180.0 + 360.0 * (k0 + off)
        hit = np.flatnonzero(ok & (((a < level) & (b >= level)) | ((a > level) & (b <= level))))
        ks.append(k0[hit] + off)
        idx.append(hit)
    ks, idx = np.concatenate(ks), np.concatenate(idx)
    return idx[np.lexsort((idx, ks))]


def _interp_log(omega, f, i):
    """Zero of f between omega[i] and omega[i+1], linear in log omega."""
    x0, x1 = math.log(omega[i]), math.log(omega[i + 1])
    f0, f1 = f[i], f[i + 1]
    return math.exp(x0 if f1 == f0 else x0 - f0 * (x1 - x0) / (f1 - f0))


def margins_from_response(omega, response):
    """Read gain, phase and delay margins off frequency-response arrays.

    Crossovers are located by linear interpolation in ``log w`` between grid points: of ``log|L|``
    for the gain crossover and of the unwrapped phase for the -180 deg crossings. With several
    crossovers the smallest margin is returned, as ``control.margin`` does.

    Parameters
    ----------
    omega : array_like
        Increasing frequencies [rad/s].
    response : array_like of complex
        ``L(j w)`` at those frequencies.

    Returns
    -------
    Margins

    Examples
    --------
    >>> w = np.logspace(-3, 1, 4000)
    >>> m = margins_from_response(w, evaluate([0.5], [1, 2, 0], w))
    >>> round(m.gain_crossover, 3), round(m.phase_margin, 2), round(m.delay_margin, 2)
    (0.248, 82.93, 5.83)
    """
    omega = np.asarray(omega, dtype=float)
    response = np.asarray(response, dtype=complex)
    if omega.ndim != 1 or omega.shape != response.shape or omega.size < 2 or np.any(np.diff(omega) <= 0) \
            or omega[0] <= 0:
        raise ValueError("expected positive increasing frequencies and a response of the same length")
    logmag = np.log(np.abs(response))
    phase = unwrapped_phase(response)
    pms, dms, wgc = [], [], []
    for i in _bracket_crossings(omega, logmag):
        w = _interp_log(omega, logmag, i)
        x = (math.log(w) - math.log(omega[i])) / (math.log(omega[i + 1]) - math.log(omega[i]))
        ph = phase[i] + x * (phase[i + 1] - phase[i])
        pm = _pm(np.exp(1j * np.radians(ph)))
        pms.append(pm)
        wgc.append(w)
        dms.append(math.radians(pm) / w if pm > 0 else 0.0)
    gms, wpc = [], []
    for k in range(int(np.floor(phase.min() / 360.0)) - 1, int(np.ceil(phase.max() / 360.0)) + 1):
        level = -180.0 + 360.0 * k
        for i in _bracket_crossings(omega, phase - level):
            w = _interp_log(omega, phase - level, i)
            mag = math.exp(float(np.interp(math.log(w), np.log(omega[i:i + 2]), logmag[i:i + 2])))
            gms.append(1.0 / mag)
            wpc.append(w)
    return _collect(pms, wgc, dms, gms, wpc)


def _collect(pms, wgc, dms, gms, wpc):
    if pms:
        j = int(np.argmin(pms))
        pm, wg = pms[j], wgc[j]
        dm = min(dms)
    else:
        pm, wg, dm = math.inf, math.nan, math.inf
    if gms:
        # the gain margin is the smallest factor above 1 that reaches -1 (python-control's choice)
        above = [g for g in gms if g > 1.0]
        g = min(above) if above else max(gms)
        gm, wp = g, wpc[gms.index(g)]
    else:
        gm, wp = math.inf, math.nan
    return Margins(float(gm), float(pm), float(wp), float(wg), float(dm))


def _pointwise(num, den, delay):
    """``w -> L(j w)`` for one frequency at a time, as :func:`evaluate` (Horner's rule, highest power first).

    The root finders of :func:`loop_margins` evaluate the loop a few thousand times; plain complex
    arithmetic costs a microsecond a value where :func:`evaluate` on an array of one costs about twenty.
    """
    n = [float(c) for c in _poly(num, "num")]
    d = [float(c) for c in _poly(den, "den")]
    if not (math.isfinite(delay) and delay >= 0):
        raise ValueError(f"expected a finite delay >= 0, got {delay!r}")
    delay = float(delay)

    def at(w):
        s = 1j * float(w)
        pn = pd = 0j
        for c in n:
            pn = pn * s + c
        for c in d:
            pd = pd * s + c
        if pd == 0:
            return complex(evaluate(n, d, w, delay))        # on a pole: inf or nan, as evaluate gives
        return pn / pd * cmath.exp(-s * delay)

    return at


def loop_margins(num, den, delay=0.0, omega=None):
    """Return the margins of ``num/den * exp(-s delay)``, located on the exact response.

    The grid of :func:`frequency_grid` (or ``omega``) brackets every crossover; Brent's method then
    solves ``|L(j w)| = 1`` and ``Im(L) = 0, Re(L) < 0`` on :func:`evaluate` itself, so the result does
    not depend on the grid spacing.

    Parameters
    ----------
    num, den : array_like
        Coefficients, highest power first.
    delay : float, optional
        Pure delay in the loop [s].
    omega : array_like, optional
        Grid used to bracket the crossovers.

    Returns
    -------
    Margins

    Examples
    --------
    >>> m = loop_margins([0.5], [1, 2, 0])
    >>> round(m.gain_crossover, 4), round(m.phase_margin, 2), round(m.delay_margin, 3)
    (0.2481, 82.93, 5.834)
    """
    if omega is None:
        omega = frequency_grid(num, den)
        if delay > 0:
            # the delay turns the phase by w delay: keep the step below 0.1 rad near the crossovers
            omega = np.union1d(omega, np.linspace(omega[0], min(omega[-1], 2000.0 / delay),
                                                  int(min(2e5, 20 * min(omega[-1], 2000.0 / delay) * delay)) + 2))
    omega = np.asarray(omega, dtype=float)
    response = evaluate(num, den, omega, delay)
    logmag = np.log(np.abs(response))
    phase = unwrapped_phase(response)

    def solve(f, i):
        lo, hi = math.log(omega[i]), math.log(omega[i + 1])
        f_lo, f_hi = f(omega[i]), f(omega[i + 1])
        if f_lo == 0 or f_hi == 0 or (f_lo > 0) == (f_hi > 0):
            # the crossing sits on a grid point (rounding may give its value either sign)
            return float(omega[i] if abs(f_lo) <= abs(f_hi) else omega[i + 1])
        return math.exp(optimize.brentq(lambda x: f(math.exp(x)), lo, hi, xtol=1e-14, rtol=1e-13))

    at = _pointwise(num, den, delay)
    pms, dms, wgc = [], [], []
    for i in _bracket_crossings(omega, logmag):
        w = solve(lambda x: math.log(abs(at(x))), i)
        pm = _pm(at(w))
        pms.append(pm)
        wgc.append(w)
        dms.append(math.radians(pm) / w if pm > 0 else 0.0)
    gms, wpc = [], []
    for i in _phase_crossings(phase):
        # on a -180 crossing the imaginary part of L changes sign; solve on it directly
        w = solve(lambda x: at(x).imag, i)
        gms.append(1.0 / abs(at(w)))
        wpc.append(w)
    return _collect(pms, wgc, dms, gms, wpc)


def delay_margin(num, den, delay=0.0):
    """Return the extra delay that brings the loop ``num/den * exp(-s delay)`` to the edge of stability.

    At each gain crossover a delay ``t`` turns the response by ``-w_c t``; the phase margin is used
    up at ``t = PM / w_c`` (PM in radians), and the smallest such value over the crossovers counts.

    Parameters
    ----------
    num, den : array_like
        Coefficients, highest power first.
    delay : float, optional
        Delay already in the loop [s].

    Returns
    -------
    float
        Delay margin [s]; 0 when a phase margin is already negative, ``inf`` without a crossover.

    Examples
    --------
    >>> round(delay_margin([0.5], [1, 2, 0]), 4)
    5.8339
    """
    return loop_margins(num, den, delay).delay_margin


def sensitivity(response):
    """Return the sensitivity ``S = 1/(1 + L)`` from loop-response values.

    ``S`` is the transfer function from an output disturbance to the output (and from the
    reference to the error): ``|S| < 1`` where feedback attenuates disturbances, ``|S| > 1`` where
    it amplifies them.

    Parameters
    ----------
    response : array_like of complex
        ``L(j w)``.

    Returns
    -------
    complex ndarray

    Examples
    --------
    >>> complex(sensitivity(1.0))
    (0.5+0j)
    """
    return 1.0 / (1.0 + np.asarray(response, dtype=complex))


def complementary_sensitivity(response):
    """Return the complementary sensitivity ``T = L/(1 + L)``, so that ``S + T = 1``.

    ``T`` maps the reference to the output and, with a minus sign, sensor noise to the output.

    Parameters
    ----------
    response : array_like of complex
        ``L(j w)``.

    Returns
    -------
    complex ndarray

    Examples
    --------
    >>> complex(complementary_sensitivity(1.0) + sensitivity(1.0))
    (1+0j)
    """
    response = np.asarray(response, dtype=complex)
    return response / (1.0 + response)


def sensitivity_peak(num, den, delay=0.0, which="S", omega=None):
    """Return the peak of ``|S|`` (or ``|T|``) of the loop and the frequency where it occurs.

    The peak ``M_s = max |S|`` is the inverse of the shortest distance from the Nyquist curve to -1.
    It is found on a grid and refined with a bounded scalar search around the best grid point.

    Parameters
    ----------
    num, den : array_like
        Loop coefficients, highest power first.
    delay : float, optional
        Delay in the loop [s].
    which : {"S", "T"}, optional
    omega : array_like, optional
        Grid for the first search.

    Returns
    -------
    peak : float
    omega_peak : float
        [rad/s]

    Examples
    --------
    >>> ms, w = sensitivity_peak([0.5], [1, 2, 0])
    >>> round(ms, 4), round(w, 4)
    (1.0862, 1.1317)
    """
    if which not in ("S", "T"):
        raise ValueError(f"which must be 'S' or 'T', got {which!r}")
    fn = sensitivity if which == "S" else complementary_sensitivity
    if omega is None:
        omega = frequency_grid(num, den)
        if delay > 0:
            omega = omega[omega <= 200.0 / delay] if np.any(omega <= 200.0 / delay) else omega
            omega = np.union1d(omega, np.linspace(omega[0], omega[-1], 4000))
    omega = np.asarray(omega, dtype=float)
    mag = np.abs(fn(evaluate(num, den, omega, delay)))
    i = int(np.nanargmax(mag))
    lo, hi = omega[max(i - 1, 0)], omega[min(i + 1, omega.size - 1)]
    if hi > lo:
        res = optimize.minimize_scalar(lambda x: -abs(complex(fn(evaluate(num, den, math.exp(x), delay)))),
                                       bounds=(math.log(lo), math.log(hi)), method="bounded",
                                       options={"xatol": 1e-12})
        w = math.exp(res.x)
        peak = -res.fun
        if peak >= mag[i]:
            return float(peak), float(w)
    return float(mag[i]), float(omega[i])


def lead_parameters(phase_lead, omega_max):
    """Return the zero and pole of the lead ``(s + z)/(s + p)`` with its largest phase lead at ``omega_max``.

    With ``alpha = p/z = (1 + sin phi)/(1 - sin phi)`` the lead's phase peaks at ``phi`` at the
    geometric mean ``sqrt(z p) = omega_max``, where its gain is ``sqrt(alpha)`` times its gain at 0...
    in the form ``(s/z + 1)/(s/p + 1)``.

    Parameters
    ----------
    phase_lead : float
        Largest phase lead ``phi`` [deg], in ``(0, 90)``.
    omega_max : float
        Frequency of the largest lead [rad/s], positive.

    Returns
    -------
    z, p : float
        Zero and pole magnitudes [rad/s], ``z < p``.

    Examples
    --------
    >>> z, p = lead_parameters(30.0, 1.0)
    >>> round(z * p, 12), round(p / z, 6)
    (1.0, 3.0)
    """
    if not (0.0 < phase_lead < 90.0):
        raise ValueError(f"a single lead gives between 0 and 90 deg; asked for {phase_lead!r} deg")
    if not omega_max > 0:
        raise ValueError(f"expected omega_max > 0, got {omega_max!r}")
    s = math.sin(math.radians(phase_lead))
    alpha = (1.0 + s) / (1.0 - s)
    return omega_max / math.sqrt(alpha), omega_max * math.sqrt(alpha)


def lead_design(num, den, phase_margin, crossover, delay=0.0):
    """Design ``C(s) = k (s + z)/(s + p)`` so that ``C L`` crosses over at ``crossover`` with ``phase_margin``.

    The lead supplies ``phi = PM - 180 - angle L(j w_c)`` (the delay's ``-w_c t`` included) with its
    largest lead at ``w_c`` (:func:`lead_parameters`); the gain ``k`` then makes ``|C L(j w_c)| = 1``.

    Parameters
    ----------
    num, den : array_like
        Plant (loop without compensator), highest power first.
    phase_margin : float
        Target phase margin [deg].
    crossover : float
        Target gain-crossover frequency [rad/s].
    delay : float, optional
        Delay in the loop [s].

    Returns
    -------
    num_C, den_C : ndarray
        ``[k, k z]`` and ``[1, p]``.

    Raises
    ------
    ValueError
        If the lead needed is not between 0 and 90 deg.

    Examples
    --------
    >>> nc, dc = lead_design([4.0], [1, 2, 0], 60.0, 3.0)
    >>> m = loop_margins(np.polymul(nc, [4.0]), np.polymul(dc, [1, 2, 0]))
    >>> round(m.gain_crossover, 6), round(m.phase_margin, 6)
    (3.0, 60.0)
    """
    value = complex(evaluate(num, den, crossover, delay))
    # phase of the plant at w_c, continuous from low frequency (the grid turns np.angle into that)
    w = np.geomspace(min(1e-6, crossover * 1e-6), crossover, 4000)
    phase = unwrapped_phase(evaluate(num, den, w, delay))[-1]
    phi = phase_margin - 180.0 - phase
    z, p = lead_parameters(phi, crossover)
    k = 1.0 / (abs(value) * abs((1j * crossover + z) / (1j * crossover + p)))
    return np.array([k, k * z]), np.array([1.0, p])


def lag_compensator(beta, crossover, decade=10.0):
    """Return the lag ``(s + z)/(s + z/beta)`` with its zero a ``decade`` below the crossover.

    It raises the gain at low frequency by ``beta`` (smaller steady errors to ramps and constant
    disturbances) while costing only about ``atan(1/decade) - atan(1/(decade beta))`` of phase at the crossover.

    Parameters
    ----------
    beta : float
        Low-frequency gain increase, ``> 1``.
    crossover : float
        Crossover frequency to protect [rad/s].
    decade : float, optional
        Ratio ``w_c / z`` (default 10).

    Returns
    -------
    num_C, den_C : ndarray

    Examples
    --------
    >>> n, d = lag_compensator(10.0, 1.0)
    >>> round(float(n[1] / d[1]), 6)          # the gain at s = 0
    10.0
    """
    if not beta > 1:
        raise ValueError(f"expected beta > 1, got {beta!r}")
    z = crossover / decade
    return np.array([1.0, z]), np.array([1.0, z / beta])


def series(*factors):
    """Multiply ``(num, den)`` pairs: the loop of several blocks in series.

    Parameters
    ----------
    *factors : tuple of (array_like, array_like)

    Returns
    -------
    num, den : ndarray

    Examples
    --------
    >>> series(([1, 1], [1, 2]), ([3], [1, 0]))
    (array([3., 3.]), array([1., 2., 0.]))
    """
    num, den = np.array([1.0]), np.array([1.0])
    for n, d in factors:
        num, den = np.polymul(num, _poly(n, "num")), np.polymul(den, _poly(d, "den"))
    return num, den


def delayed_step_response(num, den, delay, t_final, dt=None, blowup=1e6):
    """Simulate the unit step response of the unity-feedback loop ``num/den * exp(-s delay)``.

    The loop is realised in controllable canonical form, ``x' = A x + B e(t - delay)``, ``y = C x``
    (``num/den`` strictly proper), with ``e = 1 - y``. The step ``dt`` divides the delay into a whole
    number ``N`` of steps; between samples the delayed error is taken as the straight line through
    its samples (first-order hold), and the state advances by the exact matrix exponential of that
    input, so the error is of order ``dt^2``. The run stops early (the rest ``nan``) once ``|y|``
    exceeds ``blowup``, so an unstable loop cannot overflow.

    Parameters
    ----------
    num, den : array_like
        Strictly proper loop, highest power first.
    delay : float
        Pure delay [s], ``>= 0``.
    t_final : float
        Length of the run [s].
    dt : float, optional
        Largest step [s]; by default a twentieth of the fastest pole's time constant, a hundredth of
        the delay, and at most ``t_final/2000``.
    blowup : float, optional

    Returns
    -------
    TimeResponse
        Unpacks as ``t, y``: time [s] and loop output (per unit of the step; ``nan`` after a blow-up).

    Examples
    --------
    >>> t, y = delayed_step_response([0.5], [1, 2, 0], 1.0, 60.0)
    >>> bool(abs(y[-1] - 1.0) < 1e-3 and np.all(y[t < 1.0] == 0.0))
    True
    """
    num, den = _poly(num, "num"), _poly(den, "den")
    if num.size >= den.size:
        raise ValueError("expected a strictly proper loop (deg num < deg den)")
    if not (math.isfinite(delay) and delay >= 0 and math.isfinite(t_final) and t_final > 0):
        raise ValueError(f"expected delay >= 0 and t_final > 0, got {delay!r}, {t_final!r}")
    n = den.size - 1
    A = np.zeros((n, n))
    A[0, :] = -den[1:] / den[0]
    A[1:, :-1] = np.eye(n - 1)
    B = np.zeros(n)
    B[0] = 1.0
    C = np.zeros(n)
    C[n - num.size:] = num / den[0]
    if dt is None:
        fastest = float(np.max(np.abs(np.roots(den)))) if n else 0.0
        dt = t_final / 2000.0
        if fastest > 0:
            dt = min(dt, 0.05 / fastest)
        if delay > 0:
            dt = min(dt, delay / 100.0)
    if not dt > 0:
        raise ValueError(f"expected dt > 0, got {dt!r}")
    N = int(math.ceil(delay / dt - 1e-9)) if delay > 0 else 0
    if N > 0:
        dt = delay / N
    steps = int(math.ceil(t_final / dt))
    t = np.arange(steps + 1) * dt
    if N == 0:
        # no delay: the closed loop x' = (A - B C) x + B is an ordinary LTI system
        Acl = A - np.outer(B, C)
        M = np.zeros((n + 1, n + 1))
        M[:n, :n], M[:n, n] = Acl * dt, B * dt
        E = linalg.expm(M)
        y = _advance(E[:n, :n], E[:n, n][:, None], C, steps, 0, blowup)
    else:
        # first-order hold of the delayed input u(t) = e(t - delay): exact for u linear over a step
        M = np.zeros((n + 2, n + 2))
        M[:n, :n], M[:n, n], M[n, n + 1] = A * dt, B * dt, 1.0
        E = linalg.expm(M)
        Phi, gamma0, gamma1 = E[:n, :n], E[:n, n], E[:n, n + 1]   # u(t_k + s) = u_k + (s/dt)(u_k+1 - u_k)
        y = _advance(Phi, np.column_stack([gamma0 - gamma1, gamma1]), C, steps, N, blowup)
    return TimeResponse(t, y)


def _advance(Phi, Gam, C, steps, N, blowup, block=256):
    """Output ``y_k = C x_k``, ``k = 0..steps``, of ``x_k+1 = Phi x_k + Gam @ (input of step k)``, ``x_0 = 0``.

    With ``N = 0`` the input of every step is 1 (``Gam`` has one column). With a delay of ``N >= 1`` steps it
    is ``(e_k-N, e_k+1-N)`` with ``e = 1 - y`` (two columns), and 0 on the first ``N`` steps. Nothing
    that a step needs is more than ``N`` steps newer than the step, so ``m <= N`` steps at a time are one
    matrix product: ``(y over the block, x after it) = W @ (x before it, the inputs of the block)``, with
    ``C Phi^j`` and the block's impulse responses in ``W`` (a Python loop per step costs about 100 times
    more). ``y`` is ``nan`` after the first value above ``blowup`` in magnitude.
    """
    n = Phi.shape[0]
    y = np.full(steps + 1, np.nan)
    m = max(1, min(block, N if N else block, steps))
    P = np.empty((m + 1, n, n))                         # P[j] = Phi^j
    P[0] = np.eye(n)
    for j in range(m):
        P[j + 1] = Phi @ P[j]
    Cp = C @ P                                          # C Phi^j, j = 0..m
    h = Cp @ Gam                                        # (m + 1, columns): C Phi^j Gam
    if N == 0:
        # y_kb+j = C Phi^j x_kb + sum_{l<j} C Phi^l gamma; the block's input is the constant 1
        H = np.cumsum(h[:m, 0])[:, None]
        G = (P[:m].sum(axis=0) @ Gam[:, 0])[:, None]
        start, width = 0, 1
    else:
        # step k takes e_k-N (weight Gam[:, 0]) and e_k+1-N (Gam[:, 1]); input column c is e_kb-N+c
        r, c = np.arange(m)[:, None], np.arange(m + 1)[None, :]
        lag0, lag1 = r - c, r + 1 - c
        H = np.where(lag0 >= 0, h[np.clip(lag0, 0, m), 0], 0.0) \
            + np.where((c >= 1) & (lag1 >= 0), h[np.clip(lag1, 0, m), 1], 0.0)
        cols = np.arange(m + 1)
        G = np.where(cols <= m - 1, 1.0, 0.0) * (P[np.clip(m - 1 - cols, 0, m)] @ Gam[:, 0]).T \
            + np.where(cols >= 1, 1.0, 0.0) * (P[np.clip(m - cols, 0, m)] @ Gam[:, 1]).T
        start, width = N, m + 1
    W = np.block([[Cp[1:], H], [P[m], G]])              # (m + n) x (n + width)
    v = np.ones(n + width)                              # (x, inputs); x_0 = 0
    v[:n] = 0.0
    y[:min(start, steps) + 1] = 0.0                     # nothing was sent before t = delay
    kb = start
    while kb < steps:
        q = min(m, steps - kb)
        if N:
            np.subtract(1.0, y[kb - N:kb - N + width], out=v[n:])
        if q == m:
            z = W @ v
            yb = z[:m]
            v[:n] = z[m:]
        else:                                           # a short last block: its outputs only
            yb = W[:q, :n + (q + 1 if N else 1)] @ v[:n + (q + 1 if N else 1)]
        if np.max(np.abs(yb)) > blowup:
            over = int(np.flatnonzero(np.abs(yb) > blowup)[0])
            y[kb + 1:kb + 2 + over] = yb[:over + 1]
            return y
        y[kb + 1:kb + 1 + q] = yb
        kb += q
    return y


