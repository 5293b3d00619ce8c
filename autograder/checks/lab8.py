"""Checks of lab 8, "Frequency response and stability margins": expected values come from course.models.frequency.

Input design (every check draws its values from its own per-student stream, ``rng``):

* Loops ``L = num/den`` with one integrator and exactly one gain crossover, of three families:
  the arm ``K/(s(s+a))``, a three-pole loop ``K/(s(s+p1)(s+p2))`` whose gain is set through a drawn
  gain margin, and the DC-motor position loop ``Kp Kt/(s((Ls+R)(Js+B)+Kt Kb))`` (coefficients from
  1e-8 to 1e-2, crossover in the hundreds of rad/s). Arm and three-pole loops are moved along the
  frequency axis by ``s -> s/w0`` (``w0`` from 0.3 to 3 rad/s) and every coefficient is multiplied by
  a factor ``g`` (0.05 to 20), so a leading coefficient of 1 is never guaranteed.
* Fixed edge cases every student gets (values still drawn): a three-pole loop with a gain margin of
  1.03 (phase margin about +0.6 deg) and one with 0.96 (phase margin about -0.9 deg: the unwrapping
  matters); crossovers far from 1 rad/s (``w0`` = 400 and 0.004 rad/s); the motor.
* The lead design uses the arm with a delay of 0 to 15 deg of phase at the target crossover (one
  hidden case with no delay and a crossover far from 1 rad/s); targets are drawn so that the lead
  needed lies between 15 and 62 deg.
"""
import math

import numpy as np

from autograder.framework import check, expect_close, expect_true, fail
from course.models import frequency as fr
from course.models.dc_motor import DCMotor

LAB = "lab8"

#: What the graded functions may not call (enforced while each one runs, see autograder.rules); the lab
#: text states the rule where its tasks are set: the frequency response is the student's own evaluation.
FORBIDDEN_CALLS = {
    "*": ("course.models", "control.margins", "control.freqplot", "control.frequency_response",
          "control.evalfr", "control.TransferFunction.__call__", "control.lti.frequency_response",
          "control.lti.evalfr"),
}


# ---------------------------------------------------------------------------------------------
# random inputs
# ---------------------------------------------------------------------------------------------

def _sig(x, digits=6):
    return float(f"{float(x):.{digits}g}")


def _scaled(num, den, w0, g):
    """``num/den`` with ``s -> s/w0`` (coefficient of ``s^k`` times ``w0^(n-k)``) and both scaled by ``g``."""
    n = len(den) - 1
    num = [_sig(g * c * w0 ** (n - (len(num) - 1 - i))) for i, c in enumerate(num)]
    den = [_sig(g * c * w0 ** i) if c else 0.0 for i, c in enumerate(den)]
    return num, den


def _w0(rng):
    return float(10 ** rng.uniform(-0.5, 0.5))


def _g(rng):
    return float(10 ** rng.uniform(-1.3, 1.3))


def _arm(rng, w0=None):
    K, a = round(float(rng.uniform(0.2, 4.0)), 3), round(float(rng.uniform(0.5, 4.0)), 3)
    return _scaled([K], [1.0, a, 0.0], _w0(rng) if w0 is None else w0, _g(rng))


def _three_pole(rng, gm=None, w0=None):
    p1, p2 = round(float(rng.uniform(0.5, 2.0)), 2), round(float(rng.uniform(3.0, 10.0)), 2)
    gm = float(rng.uniform(1.6, 6.0)) if gm is None else gm
    K = p1 * p2 * (p1 + p2) / gm          # |L| = 1/gm where the phase is -180 deg, at sqrt(p1 p2)
    return _scaled([K], [1.0, p1 + p2, p1 * p2, 0.0], _w0(rng) if w0 is None else w0, _g(rng))


def _motor(rng):
    m = DCMotor(R=round(float(rng.uniform(1.0, 4.0)), 2), L=round(float(rng.uniform(2e-4, 2e-3)), 5),
                Kt=round(float(rng.uniform(0.02, 0.1)), 3), J=round(float(rng.uniform(2e-6, 5e-5)), 7),
                B=round(float(rng.uniform(1e-7, 1e-5)), 8))
    G = m.position_tf()
    num, den = [float(c) for c in G.num[0][0]], [float(c) for c in G.den[0][0]]
    gm1 = fr.loop_margins(num, den).gain_margin
    kp = _sig(gm1 / float(rng.uniform(2.0, 8.0)), 4)
    return [_sig(kp * c) for c in num], [_sig(c) for c in den]


def _inputs(num, den, **more):
    return {"num": num, "den": den, **more}


# ---------------------------------------------------------------------------------------------
# A. frequency response
# ---------------------------------------------------------------------------------------------

def _check_response(student, num, den, omega):
    inputs = _inputs(num, den, omega=f"{omega.size} frequencies from {omega[0]:.4g} to {omega[-1]:.4g} rad/s")
    got = student.call("freq_response", num, den, omega.copy())
    try:
        arr = np.asarray(got, dtype=complex)
    except (TypeError, ValueError):
        fail(f"expected a numpy array of complex numbers, got {type(got).__name__}", what="L(jw)", inputs=inputs)
    if arr.shape != omega.shape:
        fail(f"expected an array of shape {omega.shape} (one value per frequency), got shape {arr.shape}",
             what="L(jw)", inputs=inputs)
    expected = fr.evaluate(num, den, omega)
    expect_close(arr, expected, rtol=1e-9, atol=0.0, what="L(jw) at every frequency (complex)", inputs=inputs,
                 hint="Evaluate both polynomials at s = 1j*omega (np.polyval, highest power first) and divide.")


@check("freq_response", points=2)
def test_freq_response_public(student, rng):
    num, den = _arm(rng)
    _check_response(student, num, den, np.logspace(-2, 2, 41))


@check("freq_response", points=2, hidden=True)
def test_freq_response_hidden(student, rng):
    num, den = _three_pole(rng)
    _check_response(student, num, den, np.logspace(-1.5, 1.5, 37))
    num, den = _motor(rng)
    _check_response(student, num, den, np.logspace(0, 5, 26))
    num, den = _arm(rng, w0=0.004)
    _check_response(student, num, den, np.array([1e-4, 2e-3, 0.05]))


# ---------------------------------------------------------------------------------------------
# B. gain crossover and phase margin
# ---------------------------------------------------------------------------------------------

def _pair(got, what, inputs, function):
    if not (isinstance(got, (tuple, list)) and len(got) == 2):
        fail(f"expected a pair ({what}), got {type(got).__name__}", what=what, inputs=inputs, function=function)
    try:
        return float(got[0]), float(got[1])
    except (TypeError, ValueError):
        fail(f"expected two numbers ({what}), got {got!r}", what=what, inputs=inputs, function=function)


def _check_pm(student, num, den, label):
    inputs = _inputs(num, den)
    got = student.call("phase_margin", num, den)
    pm, wc = _pair(got, "phase margin in deg, gain crossover in rad/s", inputs, "phase_margin")
    ref = fr.loop_margins(num, den)
    expect_close(wc, ref.gain_crossover, rtol=1e-6, atol=0.0,
                 what=f"gain-crossover frequency in rad/s (second element), {label}", inputs=inputs,
                 hint="Bracket the frequency where |L| = 1 (double or halve w until |L| changes side of 1), "
                      "then bisect; a fixed grid can miss a crossover far from 1 rad/s.")
    expect_close(pm, ref.phase_margin, rtol=0.0, atol=1e-4, what=f"phase margin in degrees (first element), {label}",
                 inputs=inputs, hint="PM = angle(-L(j wc)) in degrees, between -180 and 180: negative when the "
                                     "phase at crossover is below -180 deg.")


@check("phase_margin", points=2)
def test_phase_margin_public(student, rng):
    _check_pm(student, *_arm(rng), "an arm loop")
    _check_pm(student, *_three_pole(rng), "a three-pole loop")


@check("phase_margin", points=3, hidden=True)
def test_phase_margin_hidden(student, rng):
    _check_pm(student, *_three_pole(rng, gm=1.03), "hidden loop 1")
    _check_pm(student, *_three_pole(rng, gm=0.96), "hidden loop 2")
    _check_pm(student, *_arm(rng, w0=400.0), "hidden loop 3")
    _check_pm(student, *_three_pole(rng, w0=0.004), "hidden loop 4")
    _check_pm(student, *_motor(rng), "hidden loop 5")


# ---------------------------------------------------------------------------------------------
# C. the delay margin (critical delay)
# ---------------------------------------------------------------------------------------------

def _check_dm(student, num, den, label):
    inputs = _inputs(num, den)
    got = student.call("delay_margin", num, den)
    ref = fr.loop_margins(num, den)
    try:
        got = float(got)
    except (TypeError, ValueError):
        fail(f"expected a number of seconds, got {type(got).__name__}", what="delay margin", inputs=inputs)
    expect_close(got, ref.delay_margin, rtol=1e-5, atol=0.0, what=f"delay margin in s, {label}", inputs=inputs,
                 hint="The delay turns L(j wc) by -wc t0 radians: t0 = PM (in radians) / wc (in rad/s).")
    if got > 0 and math.isfinite(got):
        # what the number means: with that much delay the Nyquist curve passes through -1
        at_crossover = complex(fr.evaluate(num, den, ref.gain_crossover, got))
        expect_close(abs(at_crossover + 1.0), 0.0, rtol=0.0, atol=1e-4,
                     what=f"|L(j wc) exp(-j wc t0) + 1| with your t0, {label}", inputs=inputs)


@check("delay_margin", points=2)
def test_delay_margin_public(student, rng):
    _check_dm(student, *_arm(rng), "an arm loop")


@check("delay_margin", points=3, hidden=True)
def test_delay_margin_hidden(student, rng):
    _check_dm(student, *_three_pole(rng), "hidden loop 1")
    _check_dm(student, *_three_pole(rng, gm=1.03), "hidden loop 2")
    _check_dm(student, *_arm(rng, w0=400.0), "hidden loop 3")
    _check_dm(student, *_motor(rng), "hidden loop 4")


# ---------------------------------------------------------------------------------------------
# D. a lead compensator for a phase-margin target, with a delay in the loop
# ---------------------------------------------------------------------------------------------

def _lead_case(rng, delay=True, w0=None):
    """An arm, a crossover ``r a`` and a target PM, redrawn until the lead needed is 15 to 62 deg."""
    for _ in range(200):
        K, a = round(float(rng.uniform(0.5, 4.0)), 3), round(float(rng.uniform(0.5, 4.0)), 3)
        scale = _w0(rng) if w0 is None else w0
        num, den = _scaled([K], [1.0, a, 0.0], scale, _g(rng))
        wc = _sig(float(rng.uniform(1.0, 4.0)) * a * scale, 4)
        t0 = _sig(math.radians(float(rng.uniform(2.0, 15.0))) / wc, 4) if delay else 0.0
        pm = round(float(rng.uniform(40.0, 65.0)), 1)
        phi = pm - 90.0 + math.degrees(math.atan(wc / (a * scale))) + math.degrees(wc * t0)
        if 15.0 <= phi <= 62.0:
            return {"num": num, "den": den, "phase_margin": pm, "crossover": wc, "delay": t0}
    raise RuntimeError("lab8: could not draw a lead-design case")   # pragma: no cover - 200 draws suffice


def _step_settles(t, y):
    """True when the response stays within 2 % of 1 over the last quarter of the run."""
    tail = y[t >= 0.75 * t[-1]]
    return bool(np.all(np.isfinite(tail)) and np.max(np.abs(tail - 1.0)) <= 0.02)


def _envelope_shrinks(t, y):
    """True when |y - 1| is smaller over the last quarter than over the second quarter (a decaying loop)."""
    if not np.all(np.isfinite(y)):
        return False
    e = np.abs(y - 1.0)
    second = e[(t >= 0.25 * t[-1]) & (t < 0.5 * t[-1])].max()
    last = e[t >= 0.75 * t[-1]].max()
    return bool(last < second)


def _check_lead(student, case, label, simulate=True):
    inputs = dict(case)
    got = student.call("lead_compensator", case["num"], case["den"], case["phase_margin"], case["crossover"],
                       case["delay"])
    if not (isinstance(got, (tuple, list)) and len(got) == 2):
        fail(f"expected a pair (num_C, den_C), got {type(got).__name__}", what="lead compensator", inputs=inputs)
    try:
        nc, dc = (np.atleast_1d(np.asarray(x, dtype=float)) for x in got)
    except (TypeError, ValueError):
        fail("expected two lists of real coefficients", what="lead compensator", inputs=inputs)
    if nc.ndim != 1 or dc.ndim != 1 or not (np.all(np.isfinite(nc)) and np.all(np.isfinite(dc))):
        fail("expected two 1-D lists of finite coefficients", what="lead compensator", inputs=inputs)
    nc, dc = np.trim_zeros(nc, "f"), np.trim_zeros(dc, "f")
    if nc.size != 2 or dc.size != 2:
        fail(f"expected first-order numerator and denominator, k (s + z) / (s + p); got degrees "
             f"{nc.size - 1} and {dc.size - 1}", what="lead compensator", inputs=inputs)
    z, p = nc[1] / nc[0], dc[1] / dc[0]
    wc, t0, pm_target = case["crossover"], case["delay"], case["phase_margin"]
    expect_true(0 < z < p, f"a lead has its zero and pole in the left half-plane with the zero slower, "
                           f"0 < z < p; yours has z = {z:.4g}, p = {p:.4g} rad/s", what="lead compensator",
                inputs=inputs)
    expect_close(math.sqrt(z * p), wc, rtol=1e-6, atol=0.0,
                 what=f"frequency of the largest phase lead sqrt(z p) in rad/s, {label}", inputs=inputs,
                 hint="Centre the lead on the crossover: z = wc/sqrt(alpha), p = wc sqrt(alpha).")
    num_l, den_l = fr.series((nc, dc), (case["num"], case["den"]))
    at_wc = complex(fr.evaluate(num_l, den_l, wc, t0))
    expect_close(abs(at_wc), 1.0, rtol=1e-6, atol=0.0, what=f"|C L(j wc)| with the delay, {label}", inputs=inputs,
                 hint="Choose the gain k after z and p, so that |k (j wc + z)/(j wc + p) L(j wc)| = 1.")
    margins = fr.loop_margins(num_l, den_l, t0)
    expect_close(margins.phase_margin, pm_target, rtol=0.0, atol=1e-3,
                 what=f"phase margin of the compensated loop with its delay, in degrees, {label}", inputs=inputs,
                 hint="The lead must supply PM - 180 - (phase of L at wc), and the delay takes wc t0 of it.")
    if simulate:
        _check_lead_in_time(num_l, den_l, case, label, inputs)


def _check_lead_in_time(num_l, den_l, case, label, inputs):
    """The compensated loop in the time domain: its delayed step settles, and its delay margin is PM/wc."""
    wc, t0 = case["crossover"], case["delay"]
    dm = math.radians(case["phase_margin"]) / wc
    t_final = 100.0 / wc
    t, y = fr.delayed_step_response(num_l, den_l, t0, t_final)
    expect_true(_step_settles(t, y), "the step response of the compensated loop with its delay did not settle "
                                     "within 2 % of 1", what=f"delayed step response, {label}", inputs=inputs)
    t, y = fr.delayed_step_response(num_l, den_l, t0 + 0.7 * dm, t_final)
    expect_true(_envelope_shrinks(t, y), "with 0.7 times the delay margin PM/wc added, the step response "
                                         "should still decay; it does not", what=f"delay margin, {label}",
                inputs=inputs)
    t, y = fr.delayed_step_response(num_l, den_l, t0 + 1.3 * dm, t_final)
    expect_true(not _envelope_shrinks(t, y), "with 1.3 times the delay margin PM/wc added, the loop should be "
                                             "unstable; it still settles, so the margin is larger than asked",
                what=f"delay margin, {label}", inputs=inputs)


@check("lead_compensator", points=3, timeout=30.0)
def test_lead_public(student, rng):
    _check_lead(student, _lead_case(rng), "your public design")


@check("lead_compensator", points=3, hidden=True, timeout=30.0)
def test_lead_hidden(student, rng):
    _check_lead(student, _lead_case(rng), "hidden design 1")
    _check_lead(student, _lead_case(rng, delay=False, w0=300.0), "hidden design 2")
    _check_lead(student, _lead_case(rng, w0=0.01), "hidden design 3", simulate=False)
