"""Checks of lab 3, "Latency and sampling": every expected value comes from course.models.latency.

Input design (drawn per student from the check's ``rng``, plus fixed cases every student gets):

* ``rightmost_delay_roots``: moderate delays (complex pairs, upper member first as the lab asks), small
  delays (far-left pairs enter the n rightmost), an unstable loop (1.3 x the critical delay) and t0 = 0.
* ``critical_delay_phase_margin``/``critical_delay_by_roots``: random loops and the notes' example; the
  crossover frequency is checked in rad/s (a result in Hz or degrees is caught).
* ``pade_order_needed``: tolerances from 1e-2 to 1e-9 (an absolute distance, not relative to |s|).
* ``discrete_loop``: d = 0, 1 and 2..4 samples of delay; compared by poles, DC gain AND the frequency
  response on the unit circle, since a delay in the feedback path instead of the forward path has the
  same poles and DC gain but another response.
* ``largest_stable_gain``: d = 0, 2 and 3..5 over periods 0.02..0.4 s.
* ``alias_frequency``: arrays with frequencies below and above fs/2, above fs and above 2 fs (several
  folds), the edges f = fs/2, f = m fs and f = 0, and a plain number.
* ``nyquist_period``: slow (T of seconds) and fast (T of milliseconds) signals, in rad/s.
"""
import control
import numpy as np

from autograder.framework import check, expect_close, expect_equal, expect_true, fail
from course.models import latency

LAB = "lab3"

#: What the graded functions may not call (enforced while each one runs, see autograder.rules); the lab
#: text states each rule where its task is set. The phase margin is found from |L(jw)| = 1, not asked of a library.
FORBIDDEN_CALLS = {
    "*": ("course.models",),
    "critical_delay_phase_margin": ("control.margin", "control.stability_margins"),
}


# ---------------------------------------------------------------------------------------------
# random inputs
# ---------------------------------------------------------------------------------------------

def _loop(rng):
    """A direct-drive loop: a = B/J in 1/s and K = A/J in 1/s^2, rounded so messages stay readable."""
    return round(float(rng.uniform(0.8, 4.0)), 3), round(float(rng.uniform(0.2, 3.0)), 3)


def _count_without_split(roots, n):
    """Grow ``n`` so that the n rightmost roots do not cut a complex pair in two."""
    while n < len(roots) and roots[n - 1].imag > 0 and abs(roots[n] - np.conj(roots[n - 1])) < 1e-9:
        n += 1
    return n


def _evaluate(sys, z):
    """A SISO transfer function's value at the points ``z`` from its coefficients."""
    num = np.atleast_1d(np.asarray(sys.num[0][0], dtype=float))
    den = np.atleast_1d(np.asarray(sys.den[0][0], dtype=float))
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        return np.polyval(num, z) / np.polyval(den, z)


def _as_complex_vector(got, what, inputs, function):
    try:
        arr = np.asarray(got, dtype=complex).ravel()
    except (TypeError, ValueError):
        fail(f"expected an array of complex roots, got {type(got).__name__}", what=what, inputs=inputs,
             function=function)
    return arr


# ---------------------------------------------------------------------------------------------
# A. rightmost roots of the delayed characteristic equation
# ---------------------------------------------------------------------------------------------

def _check_roots(student, a, K, t0, n):
    expected_all = latency.delay_roots(a, K, t0, n=n + 2)
    n = _count_without_split(expected_all, n)
    expected = expected_all[:n]
    inputs = {"a": a, "K": K, "t0": t0, "n": n}
    what = "rightmost roots of s^2 + a s + K exp(-s t0)"
    got = _as_complex_vector(student.call("rightmost_delay_roots", a, K, t0, n), what, inputs,
                             "rightmost_delay_roots")
    if got.size != n:
        fail(f"expected {n} roots, got {got.size}", what=what, inputs=inputs, function="rightmost_delay_roots")
    scale = np.abs(got) ** 2 + abs(a) * np.abs(got) + K * np.abs(np.exp(-got * t0))
    residual = np.abs(got ** 2 + a * got + K * np.exp(-got * t0)) / np.maximum(scale, 1e-300)
    expect_true(np.all(residual < 1e-8),
                "at least one returned value is not a root of the quasi-polynomial: |f(s)| is not small there. "
                "Refine every estimate with Newton's method on f(s) = s^2 + a s + K exp(-s t0) itself "
                "and drop estimates where it did not converge (a Padé model's roots are only approximations, Newton "
                "from a poor seed may wander off, and mind the sign in the exponent)",
                what=what, inputs=inputs, function="rightmost_delay_roots")
    expect_close(got, expected, rtol=1e-7, atol=1e-9, sort="complex", what=what, inputs=inputs,
                 function="rightmost_delay_roots",
                 hint="Every value is a root but not the rightmost ones: a root is missing or repeated. "
                      "Seed Newton from more points (for small t0 some roots lie far to the left).")
    expect_true(np.all(np.diff(got.real) <= 1e-9 * (1 + np.abs(got.real[1:]))),
                "the roots must be ordered rightmost first (decreasing real part)",
                what=what, inputs=inputs, function="rightmost_delay_roots")
    # the lab text: "for a complex pair, the member with positive imaginary part first"
    for i in range(got.size - 1):
        pair = abs(got[i] - np.conj(got[i + 1])) <= 1e-7 * (1 + abs(got[i])) and abs(got[i].imag) > 1e-9
        expect_true(not pair or got[i].imag > 0,
                    f"roots {i} and {i + 1} form a complex pair; the member with positive imaginary part "
                    "comes first", what=what, inputs=inputs, function="rightmost_delay_roots")


@check("rightmost_delay_roots", points=2)
def test_rightmost_roots_public(student, rng):
    a, K = _loop(rng)
    _check_roots(student, a, K, round(float(rng.uniform(1.0, 3.0)), 3), 2)


@check("rightmost_delay_roots", points=3, hidden=True)
def test_rightmost_roots_hidden(student, rng):
    a, K = _loop(rng)
    _check_roots(student, a, K, round(float(rng.uniform(0.15, 0.4)), 3), 4)      # far-left pairs come in
    a, K = _loop(rng)
    t_crit, _ = latency.critical_delay(a, K)
    _check_roots(student, a, K, round(float(1.3 * t_crit), 3), 4)               # unstable: Re s > 0
    _check_roots(student, a, K, 0.0, 2)                                         # no delay: the quadratic


# ---------------------------------------------------------------------------------------------
# B. the critical delay, twice
# ---------------------------------------------------------------------------------------------

def _check_phase_margin(student, a, K):
    inputs = {"a": a, "K": K}
    got = student.call("critical_delay_phase_margin", a, K)
    if not (isinstance(got, (tuple, list)) and len(got) == 2):
        fail("expected a pair (t_crit, omega_c)", what="critical delay from the phase margin", inputs=inputs,
             function="critical_delay_phase_margin")
    t_crit, w_c = latency.critical_delay(a, K)
    expect_close(got[1], w_c, rtol=1e-8, what="gain-crossover frequency omega_c in rad/s", inputs=inputs,
                 function="critical_delay_phase_margin",
                 hint="Solve |K / (j w (j w + a))| = 1: it is a quadratic in w^2.")
    expect_close(got[0], t_crit, rtol=1e-8, what="critical delay t_crit in s", inputs=inputs,
                 function="critical_delay_phase_margin",
                 hint="t_crit = PM / omega_c with the phase margin PM in radians; the integrator already "
                      "contributes -90 degrees of phase.")


@check("critical_delay_phase_margin", points=2)
def test_phase_margin_public(student, rng):
    _check_phase_margin(student, *_loop(rng))


@check("critical_delay_phase_margin", points=2, hidden=True)
def test_phase_margin_hidden(student, rng):
    for _ in range(3):
        _check_phase_margin(student, *_loop(rng))
    _check_phase_margin(student, 2.0, 0.5)                   # the notes' example


def _check_by_roots(student, a, K):
    inputs = {"a": a, "K": K}
    t_crit, _ = latency.critical_delay(a, K)
    got = student.call("critical_delay_by_roots", a, K)
    expect_close(got, t_crit, rtol=1e-6, what="delay in s at which the rightmost root reaches Re s = 0",
                 inputs=inputs, function="critical_delay_by_roots",
                 hint="Locate the sign change of the rightmost real part, then refine it (brentq), using the "
                      "roots of the true quasi-polynomial. It must agree with the phase-margin result.")


@check("critical_delay_by_roots", points=2)
def test_by_roots_public(student, rng):
    _check_by_roots(student, *_loop(rng))


@check("critical_delay_by_roots", points=2, hidden=True)
def test_by_roots_hidden(student, rng):
    for _ in range(2):
        _check_by_roots(student, *_loop(rng))
    _check_by_roots(student, 2.0, 0.5)                       # the notes' example


# ---------------------------------------------------------------------------------------------
# C. Padé order against accuracy
# ---------------------------------------------------------------------------------------------

def _check_pade(student, a, K, t0, tol):
    inputs = {"a": a, "K": K, "t0": t0, "tol": tol}
    got = student.call("pade_order_needed", a, K, t0, tol)
    expected = latency.pade_order_for_accuracy(a, K, t0, tol)
    if isinstance(got, float) and got.is_integer():
        got = int(got)
    if isinstance(got, np.integer):
        got = int(got)
    expect_equal(got, expected, what="smallest Padé order reaching the tolerance", inputs=inputs,
                 function="pade_order_needed",
                 hint="Compare every Padé model's closed-loop roots with the TRUE rightmost root (not with the "
                      "previous order), start at order 1, and stop at the first order that reaches tol.")


@check("pade_order_needed", points=2)
def test_pade_order_public(student, rng):
    a, K = _loop(rng)
    _check_pade(student, a, K, round(float(rng.uniform(1.0, 3.0)), 3), 1e-4)


@check("pade_order_needed", points=3, hidden=True)
def test_pade_order_hidden(student, rng):
    a, K = _loop(rng)
    for tol in (1e-2, 1e-6, 1e-9):
        _check_pade(student, a, K, round(float(rng.uniform(0.5, 4.0)), 3), tol)
    # a fast loop (roots 300 to 1000 times larger, delays as much shorter): the tolerance is an absolute
    # distance in the s-plane, so reading it relative to |s| gives another order here
    a, K = _loop(rng)
    lam = round(float(10 ** rng.uniform(2.5, 3.0)))
    t0 = round(float(rng.uniform(0.5, 4.0)), 3)
    for tol in (1e-2, 1e-4):
        _check_pade(student, a * lam, K * lam**2, t0 / lam, tol)


# ---------------------------------------------------------------------------------------------
# D. the sampled loop and its largest stable gain
# ---------------------------------------------------------------------------------------------

def _check_discrete(student, a, K, T, d):
    inputs = {"a": a, "K": K, "T": T, "d": d}
    what = "closed loop sampled with a zero-order hold"
    got = student.call("discrete_loop", a, K, T, d)
    if not isinstance(got, control.TransferFunction):
        fail(f"expected a control.TransferFunction, got {type(got).__name__}", what=what, inputs=inputs,
             function="discrete_loop")
    if got.ninputs != 1 or got.noutputs != 1:
        fail(f"expected one input and one output, got {got.ninputs} and {got.noutputs}", what=what, inputs=inputs,
             function="discrete_loop")
    expect_true(got.isdtime() and got.dt is not True and abs(float(got.dt) - T) <= 1e-12 * T,
                f"expected a discrete-time system with sampling period dt = T, got dt = {got.dt!r}",
                what=what, inputs=inputs, function="discrete_loop")
    expected = latency.discrete_poles(a, K, T, d)
    poles = np.asarray(got.poles(), dtype=complex)
    if poles.size != expected.size:
        fail(f"expected {expected.size} closed-loop poles (2 for the plant and one per sample of delay), "
             f"got {poles.size}", what=what, inputs=inputs, function="discrete_loop")
    expect_close(poles, expected, rtol=1e-6, atol=1e-8, sort="complex", what="closed-loop poles in the z-plane",
                 inputs=inputs, function="discrete_loop",
                 hint="Sample K/(s(s+a)) with method='zoh', multiply by 1/z^d, and close the loop with negative "
                      "unit feedback.")
    expect_close(float(np.real(got.dcgain())), 1.0, rtol=1e-6, what="DC gain of the closed loop (a type-1 loop "
                 "follows a constant reference exactly)", inputs=inputs, function="discrete_loop",
                 hint="Return the closed loop L/(1 + L), not the open loop L.")
    # poles and DC gain do not see where the delay sits; the frequency response does
    theta = np.array([0.3, 1.0, 2.0, 3.0])
    z = np.exp(1j * theta)
    expect_close(_evaluate(got, z), _evaluate(latency.discrete_closed_loop(a, K, T, d), z), rtol=1e-6, atol=1e-9,
                 what=f"closed-loop frequency response at z = exp(j w T), w T = {theta.tolist()} rad",
                 inputs=inputs, function="discrete_loop",
                 hint="The delay z^-d belongs in the forward path: z^-d G / (1 + z^-d G), not G / (1 + z^-d G).")


@check("discrete_loop", points=2)
def test_discrete_loop_public(student, rng):
    a, K = _loop(rng)
    _check_discrete(student, a, K, round(float(rng.uniform(0.05, 0.3)), 3), 1)


@check("discrete_loop", points=2, hidden=True)
def test_discrete_loop_hidden(student, rng):
    a, K = _loop(rng)
    _check_discrete(student, a, K, round(float(rng.uniform(0.05, 0.3)), 3), 0)
    _check_discrete(student, a, K, round(float(rng.uniform(0.05, 0.3)), 3), int(rng.integers(2, 5)))


def _check_gain(student, a, T, d):
    inputs = {"a": a, "T": T, "d": d}
    got = student.call("largest_stable_gain", a, T, d)
    expect_close(got, latency.largest_stable_gain(a, T, d), rtol=1e-6,
                 what="largest gain K (1/s^2) for which every closed-loop pole has |z| < 1", inputs=inputs,
                 function="largest_stable_gain",
                 hint="Bisect on the largest pole magnitude of the sampled loop with exactly d samples of delay; "
                      "the pair that leaves the unit circle is usually complex, not at z = -1.")


@check("largest_stable_gain", points=2)
def test_largest_gain_public(student, rng):
    a, _ = _loop(rng)
    _check_gain(student, a, round(float(rng.uniform(0.05, 0.3)), 3), 1)


@check("largest_stable_gain", points=3, hidden=True)
def test_largest_gain_hidden(student, rng):
    a, _ = _loop(rng)
    for d in (0, 2, int(rng.integers(3, 6))):
        _check_gain(student, a, round(float(rng.uniform(0.02, 0.4)), 3), d)


# ---------------------------------------------------------------------------------------------
# E. sampling and aliasing
# ---------------------------------------------------------------------------------------------

def _check_alias(student, f, fs):
    f = np.asarray(f, dtype=float) if np.ndim(f) else float(f)
    inputs = {"f": f, "fs": fs}
    got = student.call("alias_frequency", f, fs)
    # atol: an angle-based method (np.angle of exp(2 pi j f/fs)) is exact to about 1e-15 fs
    expect_close(got, latency.alias_frequency(f, fs), rtol=1e-9, atol=1e-9 * fs,
                 what="apparent frequency in Hz, in [0, fs/2]", inputs=inputs, function="alias_frequency",
                 hint="Frequencies f and f - m fs give the same samples for every integer m; the alias is the "
                      "member of that family in [0, fs/2] (fold at fs/2, not only subtract fs once).")


@check("alias_frequency", points=1)
def test_alias_frequency_public(student, rng):
    fs = round(float(rng.uniform(20.0, 500.0)), 1)
    _check_alias(student, fs * np.array([float(rng.uniform(0.05, 0.45)), float(rng.uniform(0.55, 0.95)),
                                         float(rng.uniform(1.1, 1.9))]), fs)


@check("alias_frequency", points=2, hidden=True)
def test_alias_frequency_hidden(student, rng):
    fs = round(float(rng.uniform(20.0, 500.0)), 1)
    # below and above the Nyquist frequency, above fs, above 2 fs (several folds), and the edges:
    # exactly fs/2, exactly a multiple of fs, zero
    ratios = [float(rng.uniform(0.05, 0.45)), float(rng.uniform(0.55, 0.95)), float(rng.uniform(1.05, 1.45)),
              float(rng.uniform(2.6, 7.4)), 0.5, float(rng.integers(1, 5)), 0.0]
    _check_alias(student, fs * np.array(ratios), fs)
    _check_alias(student, round(float(rng.uniform(3.6, 9.4)) * fs, 3), fs)        # a plain number


def _check_nyquist(student, omega_max):
    inputs = {"omega_max": omega_max}
    got = student.call("nyquist_period", omega_max)
    expected = np.pi / omega_max             # omega_max = omega_s / 2 = pi / T
    expect_close(got, expected, rtol=1e-9, what="longest sampling period T in s", inputs=inputs,
                 function="nyquist_period",
                 hint="omega_max must be at the Nyquist frequency: omega_max = omega_s / 2 with omega_s = 2 pi / T "
                      "in rad/s (or f_max = omega_max / (2 pi) Hz = fs / 2).")
    # an independent consequence: sampled at T, omega_max is seen at its own frequency
    if isinstance(got, float) and got > 0:
        f_max = omega_max / (2 * np.pi)
        expect_close(latency.alias_frequency(f_max, 1.0 / got), f_max, rtol=1e-9,
                     what="frequency (Hz) at which omega_max is seen when sampled with your T", inputs=inputs,
                     function="nyquist_period")


@check("nyquist_period", points=1)
def test_nyquist_period_public(student, rng):
    _check_nyquist(student, round(float(rng.uniform(2.0, 60.0)), 2))


@check("nyquist_period", points=1, hidden=True)
def test_nyquist_period_hidden(student, rng):
    _check_nyquist(student, round(float(10 ** rng.uniform(-1, 0)), 4))     # slow: T of several seconds
    _check_nyquist(student, round(float(10 ** rng.uniform(2, 4)), 1))      # fast: T of milliseconds
