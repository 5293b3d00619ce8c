"""Sections 6.1-6.4 of the lecture notes (closed loop, direct-drive arm, Laplace), recomputed by the models."""
from __future__ import annotations

import functools

import control as ct
import numpy as np
import sympy as sp

from course.examples import WorkedExample
from course.models import closed_loop, laplace
from course.models.direct_drive import DirectDriveArm

__all__ = [
    "worked_examples",
    "NOTES_STEP_EXAMPLE",
    "cltf_derivation_steps",
    "step_example",
    "convergence_counterexample",
]

_NOTES = "lecture notes 003, sec."

#: The step-response example of section 6.4: K = A/J = 1, a = B/J = 2, unit step reference.
NOTES_STEP_EXAMPLE = {"K": 1, "a": 2}


def cltf_derivation_steps():
    """Check every expression in the chain of eq. 6.4 against ``G/(1 + GH)``.

    The loop equations ``C = G E``, ``B = H C``, ``E = R - B`` (eqs. 6.1-6.3) are solved for
    ``C``, ``E`` and ``B`` in terms of ``R``; each printed step of the chain is evaluated on that
    solution and compared with ``G/(1 + GH)``.

    Returns
    -------
    list of (str, bool)
        Each step as written (sympy string) and whether it equals ``G/(1 + GH)``.

    Examples
    --------
    >>> all(ok for _, ok in cltf_derivation_steps())
    True
    """
    G, H, R, C, E, B = sp.symbols("G H R C E B")
    sol = sp.solve([sp.Eq(C, G * E), sp.Eq(B, H * C), sp.Eq(E, R - B)], [C, E, B], dict=True)[0]
    target = G / (1 + G * H)
    steps = [C / R, G * E / R, G * (R - B) / R, G / (R / (R - B)), G / ((E + B) / E), G / (1 + B / E),
             G / (1 + H * C / E)]
    return [(str(step), sp.simplify(step.subs(sol) - target) == 0) for step in steps]


@functools.lru_cache(maxsize=None)
def step_example(K=1, a=2):
    """The unit-step response of the arm, ``Theta(s) = (1/s) K/(s(s + a) + K)``, solved exactly.

    Parameters
    ----------
    K, a : int or sympy.Rational
        Loop constants ``A/J`` and ``B/J`` (exact numbers, so the algebra stays exact).

    Returns
    -------
    dict
        ``"Theta"`` (the transform, factored), ``"denominator"`` (expanded, in ``s``),
        ``"partial_fractions"`` (:class:`course.models.laplace.PartialFractions`), ``"theta"``
        (the time response, t >= 0).

    Examples
    --------
    >>> ex = step_example()
    >>> ex["Theta"]
    1/(s*(s + 1)**2)
    >>> ex["theta"]
    -t*exp(-t) + 1 - exp(-t)
    """
    s = laplace.s
    T = closed_loop.closed_loop(([K], [1, a, 0]))
    cltf = sp.Poly([sp.nsimplify(c) for c in T.num[0][0]], s).as_expr() / \
        sp.Poly([sp.nsimplify(c) for c in T.den[0][0]], s).as_expr()
    Theta = sp.factor(sp.cancel(cltf / s))
    num, den = sp.fraction(sp.cancel(Theta))
    pf = laplace.partial_fractions(num, den)
    return {"Theta": Theta, "denominator": sp.expand(den), "partial_fractions": pf,
            "theta": laplace.inverse_laplace(Theta)}


def convergence_counterexample(T=5.0):
    """Show that the convergence condition as printed in 6.3 (bounded for t < T) does not suffice.

    ``f(t) = exp(t^2)`` is continuous, so ``exp(-c t) |f(t)|`` is bounded on every finite interval
    ``[0, T]`` for every ``c``; yet its Laplace integrand ``exp(t^2 - s t)`` grows without bound for
    every real ``s``, so the transform exists nowhere. Exponential order must hold for large ``t``.

    Parameters
    ----------
    T : float, optional
        The finite horizon of the printed condition.

    Returns
    -------
    dict
        ``"bounded_before_T"``: the largest value of ``exp(-c t) f(t)`` on ``[0, T]`` for c = 1
        (finite); ``"integrand_limit"``: ``lim_{t->oo} exp(t^2 - s t)`` for s = 10 (``oo``).

    Examples
    --------
    >>> r = convergence_counterexample()
    >>> bool(np.isfinite(r["bounded_before_T"])), r["integrand_limit"]
    (True, oo)
    """
    t = laplace.t
    grid = np.linspace(0.0, T, 2001)
    bounded = float(np.max(np.exp(-grid) * np.exp(grid**2)))
    return {"bounded_before_T": bounded, "integrand_limit": sp.limit(sp.exp(t**2 - 10 * t), t, sp.oo)}


def _derivation():
    steps = cltf_derivation_steps()
    ok = all(flag for _, flag in steps)
    return WorkedExample(
        key="loop.cltf_derivation",
        title="Closed-loop transfer function from C = GE, B = HC, E = R - B (every step of the chain)",
        source=f"{_NOTES} 6.1, eqs. 6.4-6.5",
        printed="C/R = G/(1 + GH)",
        computed=f"{sum(flag for _, flag in steps)} of {len(steps)} steps equal G/(1 + GH) (sympy)",
        agrees=ok,
        note="" if ok else "a step of the printed chain does not follow from eqs. 6.1-6.3",
    )


def _arm_loop():
    K, a, D = sp.symbols("K a D", positive=True)
    G = K / (D * (D + a))
    cltf = sp.cancel(G / (1 + G))
    printed = K / (D * (D + a) + K)
    ok = sp.simplify(cltf - printed) == 0
    return WorkedExample(
        key="arm.closed_loop",
        title="Direct-drive arm with unity feedback, G = K/(D(D + a)), K = A/J, a = B/J",
        source=f"{_NOTES} 6.2, eq. 6.11",
        printed="K/(D(D + a) + K)",
        computed=str(cltf),
        agrees=ok,
    )


def _convergence():
    r = convergence_counterexample()
    return WorkedExample(
        key="laplace.convergence_condition",
        title="Condition for the Laplace integral to converge (exponential order)",
        source=f"{_NOTES} 6.3, text after eq. 6.12",
        printed="e^(-at)|f(t)| bounded for all t < T, T some finite time",
        computed=(f"exp(t^2) satisfies the printed condition (max of e^-t e^(t^2) on [0, 5] = "
                  f"{r['bounded_before_T']:.3g}) but e^(t^2 - s t) -> {r['integrand_limit']} as t -> oo, "
                  "so its transform does not exist; the bound must hold for all t > T"),
        # the printed condition holds for exp(t^2) while its transform diverges: then it is not sufficient
        agrees=not (np.isfinite(r["bounded_before_T"]) and r["integrand_limit"] == sp.oo),
        note=("The notes state the exponential-order condition on the wrong side of T: a bound for t < T "
              "holds for any continuous function on a finite interval and says nothing about convergence. "
              "The condition the kit uses is |f(t)| <= M e^(ct) for all t > T (some finite T), e.g. exp(t^2) "
              "is bounded before any T yet has no Laplace transform."),
    )


def _pairs():
    results = []
    for p in laplace.TRANSFORM_PAIRS:
        f, F = p.subs(a=sp.Rational(3, 2), omega=2, n=3)
        results.append(sp.simplify(laplace.laplace_transform(f) - F) == 0)
    ok = all(results)
    return WorkedExample(
        key="laplace.table_pairs",
        title="Table of Laplace transform pairs, each transformed by sympy (a = 3/2, omega = 2, n = 3)",
        source=f"{_NOTES} 6.3, Table 6.1",
        printed=f"{len(laplace.TRANSFORM_PAIRS)} pairs",
        computed=f"{sum(results)} of {len(results)} pairs reproduced",
        agrees=ok,
        note="" if ok else "a pair of the table does not match sympy's transform",
    )


def _theorems():
    tests = [sp.sin(3 * laplace.t), laplace.t**2 * sp.exp(-laplace.t)]
    results = {th.name: all(th.check(f) for f in tests) for th in laplace.THEOREMS}
    ok = all(results.values())
    return WorkedExample(
        key="laplace.theorems",
        title="Derivative, integral and shifting theorems checked on sin 3t and t^2 e^-t",
        source=f"{_NOTES} 6.3, Table 6.2",
        printed="L[df/dt] = sF(s) - f(0+); L[int_0^t f] = F(s)/s; L[f(t-t0)u(t-t0)] = e^(-t0 s) F(s)",
        computed=", ".join(f"{name}: {'holds' if flag else 'fails'}" for name, flag in results.items()),
        agrees=ok,
    )


def _operator_identity():
    t, s = laplace.t, laplace.s
    f = sp.cos(t)
    lhs = laplace.laplace_transform(sp.diff(f, t))
    rhs = s * laplace.laplace_transform(f)
    gap = sp.simplify(rhs - lhs)
    ok = gap == 0
    return WorkedExample(
        key="laplace.operator_identity",
        title="Replacing D by s: L[Df] = s L[f] (section 6.4) tried on f = cos t",
        source=f"{_NOTES} 6.4, first display",
        printed="L[Df(t)] = s L[f(t)]",
        computed=f"s L[f] - L[Df] = {gap} = f(0+)",
        agrees=ok,
        note=("Table 6.2 gives L[df/dt] = sF(s) - f(0+); section 6.4 quotes it without the f(0+) term. The "
              "shortened form holds only when the signal starts at rest (zero initial conditions), which is the "
              "assumption behind a transfer function, so eq. 6.14 stands; for cos t the two sides differ by 1."),
    )


def _step_denominator():
    ex = step_example(**NOTES_STEP_EXAMPLE)
    s = laplace.s
    printed_den = s**2 * (s + 2) + 1
    den = ex["denominator"]
    ok = sp.expand(printed_den - den) == 0
    return WorkedExample(
        key="arm.step_transform",
        title="Unit step into the arm with K = 1, a = 2: Theta(s) = (1/s) K/(s(s + a) + K)",
        source=f"{_NOTES} 6.4, eq. 6.15",
        printed="1/(s^2(s + 2) + 1) = 1/(s(s + 1)^2)",
        computed=f"Theta(s) = 1/({den}) = {ex['Theta']}",
        agrees=ok,
        note=("The middle expression of eq. 6.15 is a typo: s^2(s + 2) + 1 = s^3 + 2s^2 + 1, whereas "
              f"(1/s)/(s(s + 2) + 1) has denominator s(s(s + 2) + 1) = {den}; the factored form 1/(s(s + 1)^2) "
              "printed on the right is correct."),
    )


def _step_partial_fractions():
    pf = step_example(**NOTES_STEP_EXAMPLE)["partial_fractions"]
    s = laplace.s
    printed = 1 / s - 1 / (s + 1) - 1 / (s + 1) ** 2
    ok = sp.simplify(pf.expr - printed) == 0
    terms = ", ".join(f"{c}/(s - ({p}))^{k}" for p, k, c in pf.as_list())
    return WorkedExample(
        key="arm.step_partial_fractions",
        title="Partial fractions of 1/(s(s + 1)^2), a repeated pole at s = -1",
        source=f"{_NOTES} 6.4, eq. 6.16",
        printed="1/s + (-1)/(s + 1) + (-1)/(s + 1)^2",
        computed=f"{pf.expr}  [terms: {terms}]",
        agrees=ok,
        note="" if ok else "the printed coefficients do not reassemble 1/(s(s + 1)^2)",
    )


def _step_time_response():
    ex = step_example(**NOTES_STEP_EXAMPLE)
    arm = DirectDriveArm.from_K_a(NOTES_STEP_EXAMPLE["K"], NOTES_STEP_EXAMPLE["a"])
    m = arm.step_metrics()
    # Nothing is printed to compare with, so the closed form is held against a simulated step instead.
    t = np.linspace(0.0, 10.0, 401)
    closed_form = sp.lambdify(laplace.t, ex["theta"], "numpy")(t)
    simulated = ct.step_response(arm.closed_loop(), T=t).outputs
    matches = bool(np.max(np.abs(np.asarray(closed_form, float) - np.squeeze(simulated))) < 1e-6)
    return WorkedExample(
        key="arm.step_time_response",
        title="Time response of the step example (the notes stop after the partial fractions)",
        source=f"{_NOTES} 6.4, after eq. 6.16",
        printed=None,
        computed=(f"theta(t) = {ex['theta']} for t >= 0; {arm.classify()} (zeta = {arm.damping_ratio:g}); "
                  f"simulated: rise time {m.rise_time:.3f} s, overshoot {m.overshoot:.2g} %, "
                  f"2 % settling {m.settling_time:.3f} s; closed form equals the simulated step: {matches}"),
        agrees=matches,
        note="" if matches else "the inverse transform does not match the simulated step response",
    )


def worked_examples():
    """Return the worked examples of sections 6.1-6.4.

    Returns
    -------
    list of WorkedExample

    Examples
    --------
    >>> [ex.key for ex in worked_examples() if not ex.agrees]
    ['laplace.convergence_condition', 'laplace.operator_identity', 'arm.step_transform']
    """
    return [_derivation(), _arm_loop(), _convergence(), _pairs(), _theorems(), _operator_identity(),
            _step_denominator(), _step_partial_fractions(), _step_time_response()]
