# course/examples/latency.py
"""Section 6.5 of the lecture notes (digital control, computational latency), recomputed by the models."""
from __future__ import annotations

import functools

import numpy as np
import sympy

from course.examples import WorkedExample
from course.models import latency

__all__ = ["worked_examples", "shift_theorem_check", "NOTES_EXAMPLE"]

_NOTES = "lecture notes 003, sec. 6.5"

#: The loop of the notes' latency example (Figure 6.9): a = B/J = 2 1/s, K = A/J = 0.5 1/s^2.
NOTES_EXAMPLE = {"a": 2.0, "K": 0.5}

# Equation and figure numbers the notes actually print (chapter 6), read from the source document.
# The numbering jumps from 6.16 to 6.20 and from Figure 6.5 to Figure 6.7.
_EQUATIONS_PRINTED = tuple(f"6.{i}" for i in [*range(1, 17), *range(20, 28)])
_FIGURES_PRINTED = tuple(f"6.{i}" for i in [*range(1, 6), *range(7, 15)])


@functools.lru_cache(maxsize=1)
def shift_theorem_check(include_printed=True):
    """Compare the delayed-signal transform as the notes derive it (eq. 6.20) with sympy's.

    For test signals ``f`` (a decaying exponential, a ramp, a sine), sympy transforms the delayed
    signal ``f(t - t0) u(t - t0)``; the result is compared with ``e^{-s t0} F(s)`` (the shifting
    theorem, no extra constant) and, for the exponential and the ramp, with the middle line of
    eq. 6.20, whose integral starts at ``t0``.

    Parameters
    ----------
    include_printed : bool, optional
        Also evaluate the printed middle line (slow: a few seconds of symbolic integration).

    Returns
    -------
    dict
        ``"exact_minus_shift"``: list of simplified differences ``L[f(t-t0)u(t-t0)] - e^{-s t0} F(s)``;
        ``"printed_minus_shift"``: the same for the printed middle line (integral from ``t0``), or an
        empty list without ``include_printed``.

    Examples
    --------
    >>> r = shift_theorem_check()
    >>> r["exact_minus_shift"]
    [0, 0, 0]
    >>> any(d != 0 for d in r["printed_minus_shift"])
    True
    """
    t, tp = sympy.symbols("t t_p", positive=True)
    s, t0 = sympy.symbols("s t_0", positive=True)
    signals = [sympy.exp(-t), t, sympy.sin(t)]
    exact, printed = [], []
    for f in signals:
        F = sympy.laplace_transform(f, t, s, noconds=True)
        delayed = sympy.laplace_transform(f.subs(t, t - t0) * sympy.Heaviside(t - t0), t, s, noconds=True)
        exact.append(sympy.simplify(delayed - sympy.exp(-s * t0) * F))
        if not include_printed or f.has(sympy.sin):
            continue                  # the printed line is tested on exp(-t) and t (sin t takes seconds)
        as_printed = sympy.exp(-s * t0) * sympy.integrate(f.subs(t, tp) * sympy.exp(-s * tp), (tp, t0, sympy.oo),
                                                          conds="none")
        printed.append(sympy.simplify(as_printed - sympy.exp(-s * t0) * F))
    return {"exact_minus_shift": exact, "printed_minus_shift": printed}


def _undelayed_roots():
    a, K = NOTES_EXAMPLE["a"], NOTES_EXAMPLE["K"]
    roots = latency.delay_roots(a, K, 0.0, n=2)
    real_negative = bool(np.all(roots.imag == 0) and np.all(roots.real < 0))
    return WorkedExample(
        key="latency.undelayed_roots",
        title="Roots of s^2 + a s + K for the latency example, a = 2, K = 0.5, without delay",
        source=f"{_NOTES}.1 (text after eq. 6.22)",
        printed="two negative, real roots",
        computed="s = " + ", ".join(f"{r.real:.4f}" for r in roots) + " 1/s (real: "
                 f"{bool(np.all(roots.imag == 0))}, negative: {bool(np.all(roots.real < 0))})",
        agrees=real_negative,
    )


def _roots_as_delay_grows():
    a, K = NOTES_EXAMPLE["a"], NOTES_EXAMPLE["K"]
    delays = [0.0, 0.25, 0.5, 0.75]
    roots = [latency.delay_roots(a, K, t, n=2) for t in delays]
    fast = [r[1].real for r in roots]
    slow = [r[0].real for r in roots]
    t_merge, s_merge = latency.real_root_merge(a, K)
    after = latency.delay_roots(a, K, 1.5 * t_merge, n=1)[0]
    fast_moves_right = bool(np.all(np.diff(fast) > 0))
    return WorkedExample(
        key="latency.most_stable_root_moves_right",
        title="How the two real roots of the a = 2, K = 0.5 loop move as the delay grows (Figure 6.9)",
        source=f"{_NOTES}.1 (Figure 6.9 and the text after it)",
        printed="most stable root ... displaced in the positive direction",
        computed=("t0 = " + ", ".join(f"{t:g}" for t in delays) + " s: fast root "
                  + ", ".join(f"{x:.4f}" for x in fast) + "; slow root " + ", ".join(f"{x:.4f}" for x in slow)
                  + f" 1/s; they meet at s = {s_merge:.4f} 1/s when t0 = {t_merge:.4f} s and then leave the "
                  f"real axis (at t0 = {1.5 * t_merge:.4f} s: {after.real:.4f} +- {abs(after.imag):.4f}j)"),
        agrees=fast_moves_right,
        note=("The printed remark holds for the fast root. The slow, dominant root moves the other way at first "
              "(a short delay makes the slowest decay faster), until the two real roots merge; past that delay "
              "they form a complex pair, the response oscillates, and the pair drifts right towards the "
              "imaginary axis."),
    )


def _critical_delay():
    a, K = NOTES_EXAMPLE["a"], NOTES_EXAMPLE["K"]
    t_crit, w_c = latency.critical_delay(a, K)
    t_track = latency.critical_delay_by_tracking(a, K)
    same = bool(abs(t_crit - t_track) <= 1e-8 * t_crit)
    return WorkedExample(
        key="latency.critical_delay",
        title="Delay at which the a = 2, K = 0.5 loop becomes marginally stable",
        source=f"{_NOTES}.1 (not computed in the notes)",
        printed=None,
        computed=(f"t0 = {t_crit:.4f} s from the phase margin at w_c = {w_c:.4f} rad/s; "
                  f"{t_track:.4f} s where the rightmost root crosses Re s = 0"),
        agrees=same,
        note="" if same else "The two methods disagree; this is a defect of the kit, not of the notes.",
    )


def _shift_theorem():
    r = shift_theorem_check()
    exact_ok = all(d == 0 for d in r["exact_minus_shift"])
    printed_ok = all(d == 0 for d in r["printed_minus_shift"])
    return WorkedExample(
        key="latency.eq_6_20_shift",
        title="Transform of a delayed signal (eq. 6.20)",
        source=f"{_NOTES}.1, eq. 6.20",
        printed="F'(s) = e^{-s t0} (integral from t0 to infinity of f(t') e^{-s t'} dt') = e^{-s t0} F(s) + C",
        computed=("L[f(t - t0) u(t - t0)] - e^{-s t0} F(s) = "
                  + ", ".join(str(d) for d in r["exact_minus_shift"])
                  + " for f = e^{-t}, t, sin t; the printed middle line (integral from t0) does not reduce to "
                  "e^{-s t0} F(s): for f = e^{-t} it is off by " + sympy.sstr(r["printed_minus_shift"][0])),
        agrees=bool(exact_ok and printed_ok),
        note=("The shifting theorem holds exactly, with no added constant: after the substitution t' = t - t0 "
              "the integral runs from -t0 (not t0) to infinity, and it reduces to the integral from 0 because the "
              "delayed signal is zero before t0 (the integrand should carry the step u(t - t0), and the first line "
              "should read dt'). With the printed lower limit t0 the result would be wrong by the part of F "
              "accumulated over the first t0 seconds; the '+ C' has no source and should be dropped."),
    )


def _equation_reference():
    a, K = sympy.symbols("a K", positive=True)
    s = sympy.symbols("s")
    delayed_at_zero = (s ** 2 + a * s + K * sympy.exp(-s * sympy.Symbol("t_0"))).subs("t_0", 0)
    undelayed = sympy.denom(sympy.together(K / (s * (s + a) + K)))      # eq. 6.14's denominator
    same_polynomial = sympy.expand(delayed_at_zero - undelayed) == 0
    exists = "6.19" in _EQUATIONS_PRINTED
    figure_exists = "6.6" in _FIGURES_PRINTED
    return WorkedExample(
        key="latency.eq_6_19_reference",
        title="Which equation the delayed characteristic equation reduces to at t0 = 0",
        source=f"{_NOTES}.1 (text after eq. 6.22)",
        printed="identical to the original (Equation 6.19) ... the original system (see Figure 6.6)",
        computed=(f"at t0 = 0, s^2 + a s + K e^(-s t0) = {sympy.sstr(sympy.expand(delayed_at_zero))}, the "
                  f"denominator of eq. 6.14 ({same_polynomial}); eq. 6.19 printed: {exists}; "
                  f"Figure 6.6 printed: {figure_exists}"),
        agrees=bool(exists and figure_exists),
        note=("The notes number no equation 6.17 to 6.19 and show no Figure 6.6; the undelayed characteristic "
              "polynomial the text means is s^2 + a s + K, the denominator of eq. 6.14 (eq. 6.11 in operator "
              "form), whose roots for a = 2, K = 0.5 are the two negative real ones."),
    )


def _sampling_theorem():
    f = 5.0                       # Hz, any frequency; sampled at exactly twice it
    fs = 2.0 * f
    k = np.arange(64)
    samples = np.sin(2 * np.pi * f * k / fs)
    peak = float(np.max(np.abs(samples)))
    lost = peak < 1e-9
    just_above = latency.alias_frequency(f, 2.2 * f)
    return WorkedExample(
        key="latency.sampling_theorem_bound",
        title="Sampling at exactly twice a signal's frequency",
        source=f"{_NOTES}, item 1 (the Sampling Theorem)",
        printed="the sampling frequency must be at least twice the highest frequency component",
        computed=(f"a {f:g} Hz sine sampled at {fs:g} Hz gives samples of largest magnitude {peak:.1e} "
                  f"(the signal is invisible); at {2.2 * f:g} Hz it is seen at {float(just_above):g} Hz"),
        agrees=not lost,
        note=("The bound must be strict: at exactly twice the frequency every sample of a sine can fall on a "
              "zero crossing (in general only the product of amplitude and sin(phase) survives), so the sampling "
              "frequency must exceed twice the highest frequency present."),
    )


def worked_examples():
    """Return the section 6.5 examples, recomputed.

    Returns
    -------
    list of WorkedExample

    Examples
    --------
    >>> [ex.key for ex in worked_examples()][:2]
    ['latency.undelayed_roots', 'latency.most_stable_root_moves_right']
    """
    return [_undelayed_roots(), _roots_as_delay_grows(), _critical_delay(), _shift_theorem(),
            _equation_reference(), _sampling_theorem()]
