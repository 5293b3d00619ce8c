"""Checks of lab 2, "Laplace transforms": expected values come from course.models.laplace.

Students return sympy expressions; they are compared by value at sample points (of s or of t),
so any algebraically equal form passes and the symbols only need the right names.

The expected values are computed without sympy's transforms (which cost about 0.3 s a call and are
what a student calls too): forward transforms from the table in closed form, inverse transforms
numerically as the impulse response c^T e^{A t} b of a state-space realisation, partial fractions by
a linear solve, initial and final values in closed form per case. ``tests/autograder/
test_check_references.py`` compares each with course.models.laplace. They depend on the inputs
only, so each is cached per input: a grading worker computes a recurring case once.

Input design (drawn per student, plus fixed cases every student gets):

* ``transform``: the six table shapes with random parameters and a factor c != 1, plus the notes' example.
* ``inverse``: repeated poles in every hidden draw, a pole at 0, complex pairs.
* ``residues``: double and triple poles, a pole at 0 among the candidates, leading coefficient != 1.
* ``arm_step_transform``/``arm_step_response``: under-, critically (a^2 = 4 K exactly) and overdamped
  arms with final value 1, every pole rational, and the notes' example.
* ``initial_final_values``: final values that are not 1 (c z / (p q)), zero, none because of an
  oscillation (poles on the imaginary axis), a growing mode, and a double pole at s = 0.
"""
import functools

import numpy as np
import scipy.linalg
import sympy

from autograder.framework import WrongType, check, expect_close, expect_equal, fail
from course.models import laplace as lp

LAB = "lab2"

#: What the graded functions may not call (enforced while each one runs, see autograder.rules); the lab
#: text states each rule where its task is set. The residues come from the formula, not from a partial-fraction routine.
FORBIDDEN_CALLS = {
    "*": ("course.models",),
    "residues": ("sympy.polys.partfrac",),
}

t, s = lp.t, lp.s


# ---------------------------------------------------------------------------------------------
# comparing expressions by value
# ---------------------------------------------------------------------------------------------

def _values(expr, name, points, what, inputs):
    """Evaluate a returned expression at points of the variable called ``name``."""
    if isinstance(expr, (tuple, list)):
        fail(f"expected one sympy expression, got a {type(expr).__name__} of {len(expr)} items "
             "(did you forget noconds=True?)", what=what, inputs=inputs)
    if not isinstance(expr, sympy.Basic):
        fail(f"expected a sympy expression in {name}, got {type(expr).__name__}", what=what, inputs=inputs)
    symbols = expr.free_symbols
    others = sorted({str(x) for x in symbols} - {name})
    if others:
        fail(f"expected a function of {name} only, but the result contains {others}", what=what, inputs=inputs)
    if symbols and all(isinstance(p, (int, float)) and p > 0 for p in points):
        # Heaviside(t) is exactly 1 at every point here (all > 0); evalf has no rule for it and goes a
        # slow way round (5-10x the time of the rest of an inverse transform's value)
        expr = expr.xreplace({sympy.Heaviside(x): sympy.S.One for x in symbols})
    out = []
    for p in points:
        point = sympy.sympify(p)
        try:
            # evalf with subs evaluates the tree at the point (adaptive precision) without first rebuilding
            # it with the number in it, which costs about as much again
            value = expr.evalf(subs={x: point for x in symbols})
            if not value.is_number or value.has(sympy.nan, sympy.zoo):
                raise TypeError
            out.append(complex(value))
        except (TypeError, ValueError, AttributeError):
            try:  # what evalf leaves unevaluated (a condition of a Piecewise, ...) is substituted first
                out.append(complex(sympy.N(expr.subs({x: p for x in symbols}))))
            except (TypeError, ValueError):
                fail(f"the result does not evaluate to a number at {name} = {p}", what=what, inputs=inputs)
    return np.array(out)


def _frozen(array):
    """``array`` made read-only: a cached reference is shared by every submission a worker grades."""
    array.flags.writeable = False
    return array


@functools.lru_cache(maxsize=512)
def _expected_values(expr, name, points):
    """The values of a reference expression (built by the checks, never by a student) at ``points``.

    Cached: the fixed cases recur in every submission and the drawn ones in many, and a grading
    worker evaluates them once instead of once per submission.
    """
    return _frozen(_values(expr, name, points, "the reference", {}))


def _numeric_inverse(F, times):
    """f(t) of a strictly proper rational F(s) at ``times``: the impulse response c^T e^{A t} b.

    A controllable canonical realisation of F and scipy's matrix exponential: an independent method
    (no partial fractions, no sympy transform), exact to rounding for repeated poles too. Cached per
    (F, times) for the reason given in :func:`_expected_values`.
    """
    return _numeric_inverse_cached(F, tuple(float(x) for x in times))


@functools.lru_cache(maxsize=512)
def _numeric_inverse_cached(F, times):
    # no cancel(): a factor common to num and den leaves a non-minimal realisation of the same F(s),
    # whose impulse response is the same
    num, den = sympy.together(F).as_numer_denom()
    n = np.array([float(c) for c in sympy.Poly(num, s).all_coeffs()])
    d = np.array([float(c) for c in sympy.Poly(den, s).all_coeffs()])
    n, d = n / d[0], d / d[0]
    order = d.size - 1
    if n.size > order:
        raise ValueError(f"expected a strictly proper F(s), got {F}")
    A = np.zeros((order, order))
    A[0, :] = -d[1:]
    A[1:, :-1] = np.eye(order - 1)
    c = np.concatenate([np.zeros(order - n.size), n])
    # one call for every time (expm takes a stack of matrices)
    return _frozen(scipy.linalg.expm(A[None] * np.array(times, dtype=float)[:, None, None])[:, :, 0] @ c)


def _expect_same_function(got, expected, name, points, what, inputs, hint=None):
    """Compare ``got`` at ``points`` with ``expected`` (an expression, or its values at the points)."""
    if isinstance(expected, np.ndarray):
        exp_values = expected.astype(complex)
    else:
        exp_values = _expected_values(expected, name, tuple(points))
    got_values = _values(got, name, points, what, inputs)
    shown = ", ".join(f"{p:g}" if isinstance(p, float) else str(p) for p in points)
    expect_close(got_values, exp_values, rtol=1e-7, atol=1e-10,
                 what=f"{what}, evaluated at {name} = {shown}", inputs=inputs, hint=hint)


def _rational(rng, low, high, denominator=4):
    return sympy.Rational(int(rng.integers(low * denominator, high * denominator + 1)), denominator)


# ---------------------------------------------------------------------------------------------
# A. forward transform
# ---------------------------------------------------------------------------------------------

def _time_function(rng):
    """A table function with random parameters, times a random factor; returns (f, abscissa, F).

    F is the transform written from the table (not computed by sympy).
    """
    a = _rational(rng, 1, 3)
    w = int(rng.integers(1, 5))
    n = int(rng.integers(2, 5))
    c = int(rng.integers(2, 6))
    kind = int(rng.integers(0, 6))
    f, sigma, F = [
        (c * sympy.exp(-a * t), -a, c / (s + a)),
        (c * t**n, 0, c * sympy.factorial(n) / s ** (n + 1)),
        (c * sympy.exp(-a * t) * sympy.cos(w * t), -a, c * (s + a) / ((s + a) ** 2 + w**2)),
        (c * t ** (n - 1) * sympy.exp(-a * t), -a, c * sympy.factorial(n - 1) / (s + a) ** n),
        (c * sympy.sinh(a * t), a, c * a / (s**2 - a**2)),
        (c * sympy.sin(w * t) + t, 0, c * w / (s**2 + w**2) + 1 / s**2),
    ][kind]
    return f, float(sigma), F


def _check_transform(student, f, sigma, expected):
    inputs = {"f": f}
    try:
        got = student.call("transform", f)
    except WrongType as exc:
        # the usual cause: laplace_transform without noconds=True returns (F, abscissa, condition), and the
        # condition (a sympy boolean) cannot travel back; say so rather than only naming the type
        fail(f"transform returned the wrong kind of value ({exc.detail}); if it came from sympy.laplace_transform "
             "without noconds=True, that is a tuple (F, abscissa, conditions): return F(s) alone",
             what="F(s) = L[f(t)]", inputs=inputs)
    points = [sigma + 1.5, sigma + 3.0, sigma + 2.0 + 1.0j]
    _expect_same_function(got, expected, "s", points, "F(s) = L[f(t)]", inputs,
                          hint="F(s) is the integral of f(t) exp(-s t) from 0 to infinity; sympy.laplace_transform(f, t, s, noconds=True).")


@check("transform", points=1)
def test_transform_public(student, rng):
    _check_transform(student, sympy.exp(-2 * t) * sympy.sin(3 * t), -2.0, 3 / ((s + 2) ** 2 + 9))
    _check_transform(student, *_time_function(rng))


@check("transform", points=2, hidden=True)
def test_transform_hidden(student, rng):
    for _ in range(3):
        _check_transform(student, *_time_function(rng))


# ---------------------------------------------------------------------------------------------
# B. inverse transform
# ---------------------------------------------------------------------------------------------

def _transform_function(rng, kinds=(0, 1, 2, 3)):
    """A rational F(s) of one of four shapes; kinds 0 and 3 have a repeated pole.

    A triple pole (kind 0, n = 3) sits at a whole number: sympy's inverse finds c/(s + a)^3 in its
    table only then, and falls back to a contour integral (0.5 to 1 s of the student's time) at a = 11/4.
    Double poles keep the quarter-step shifts.
    """
    a = _rational(rng, 1, 3)
    w = int(rng.integers(1, 5))
    n = int(rng.integers(2, 4))
    c = int(rng.integers(2, 6))
    kind = int(rng.choice(kinds))
    triple_shift = sympy.Integer(int(rng.integers(1, 4)))
    return [
        c / (s + (a if n == 2 else triple_shift)) ** n,
        c * (s + a) / ((s + a) ** 2 + w**2),
        c / (s * (s + a)),
        (c * s + 1) / ((s + a) * (s + a + 1) ** 2),
    ][kind]


def _check_inverse(student, F):
    inputs = {"F": F}
    got = student.call("inverse", F)
    times = [0.3, 1.1, 2.7]
    _expect_same_function(got, _numeric_inverse(F, times), "t", times, "f(t) = L^-1[F(s)]", inputs,
                          hint="sympy.inverse_laplace_transform(F, s, t); a Heaviside(t) factor is fine for t > 0.")


@check("inverse", points=1, timeout=30)
def test_inverse_public(student, rng):
    _check_inverse(student, 1 / (s * (s + 1) ** 2))
    _check_inverse(student, _transform_function(rng))


@check("inverse", points=2, hidden=True, timeout=30)
def test_inverse_hidden(student, rng):
    _check_inverse(student, _transform_function(rng, kinds=(0, 3)))     # always one repeated pole
    for _ in range(2):
        _check_inverse(student, _transform_function(rng))


# ---------------------------------------------------------------------------------------------
# C. partial fractions with repeated poles
# ---------------------------------------------------------------------------------------------

def _rational_function(rng, multiplicities):
    """Integer poles with the given multiplicities, leading coefficient != 1, lower-degree integer numerator."""
    poles = [int(p) for p in rng.choice(np.arange(-5, 1), size=len(multiplicities), replace=False)]
    lead = int(rng.integers(2, 4))
    den = [lead]    # lead * prod (s - p)^m, expanded in exact integer arithmetic
    for p, m in zip(poles, multiplicities):
        for _ in range(m):
            den = [a - p * b for a, b in zip(den + [0], [0] + den)]
    degree = sum(multiplicities)
    num = [int(rng.integers(1, 6))] + [int(x) for x in rng.integers(-3, 4, size=degree - 1)]
    return num, den


def _as_term_dict(terms, what, inputs):
    if not isinstance(terms, (list, tuple)):
        fail(f"expected a list of (pole, power, coefficient) tuples, got {type(terms).__name__}", what=what,
             inputs=inputs)
    table = {}
    for item in terms:
        if not (isinstance(item, (list, tuple)) and len(item) == 3):
            fail(f"every term must be a (pole, power, coefficient) triple, got {item!r}", what=what, inputs=inputs)
        pole, power, coefficient = item
        try:
            key = (complex(sympy.N(pole)), int(power))
            value = complex(sympy.N(coefficient))
        except (TypeError, ValueError):
            fail(f"the term {item!r} is not made of numbers", what=what, inputs=inputs)
        if abs(value) > 1e-12:
            key = (complex(round(key[0].real, 6), round(key[0].imag, 6)), key[1])
            table[key] = table.get(key, 0) + value
    return table


def _partial_fraction_terms(num, den):
    """``{(pole, power): coefficient}`` of num/den by matching coefficients (a linear solve, no sympy.apart).

    num/den = sum c_pk / (s - p)^k  <=>  num = sum c_pk den / (s - p)^k, a square linear system in the c_pk;
    the poles are sympy's exact roots of den (integers here), the solve is in floating point. Cached
    per (num, den) for the reason given in :func:`_expected_values`; each caller gets its own dict.
    """
    return dict(_partial_fraction_terms_cached(tuple(num), tuple(den)))


@functools.lru_cache(maxsize=512)
def _partial_fraction_terms_cached(num, den):
    num, den = list(num), list(den)
    D = sympy.Poly(den, s)
    roots = [(complex(p), int(m)) for p, m in sympy.roots(D).items()]
    degree, lead = D.degree(), float(D.LC())
    columns, keys = [], []
    for p, m in roots:
        for power in range(1, m + 1):
            others = [q for q, mq in roots for _ in range(mq - (power if q == p else 0))]
            poly = lead * np.poly(others) if others else np.array([lead])
            columns.append(np.concatenate([np.zeros(degree - poly.size, dtype=complex), poly]))
            keys.append((complex(round(p.real, 6), round(p.imag, 6)), power))
    rhs = np.array([float(c) for c in num], dtype=complex)
    rhs = np.concatenate([np.zeros(degree - rhs.size, dtype=complex), rhs])
    coefficients = np.linalg.solve(np.array(columns).T, rhs)
    scale = max(1.0, float(np.max(np.abs(coefficients))))
    return tuple((key, complex(value)) for key, value in zip(keys, coefficients) if abs(value) > 1e-12 * scale)


def _check_residues(student, num, den):
    inputs = {"num": num, "den": den}
    what = "partial-fraction terms (pole, power, coefficient)"
    got = _as_term_dict(student.call("residues", num, den), what, inputs)
    expected = _partial_fraction_terms(num, den)
    shown = sorted(((p.real, k) for p, k in expected), reverse=True)
    got_keys = sorted(((p.real, k) for p, k in got), reverse=True)
    expect_equal(len(got), len(expected), what="number of nonzero terms (one per pole and power)", inputs=inputs,
                 hint="A pole of multiplicity m gives m terms, powers 1 to m.")
    expect_equal(got_keys, shown, what="the (pole, power) pairs of the nonzero terms", inputs=inputs,
                 hint="A pole of multiplicity m gives m terms, powers 1 to m.")
    keys = sorted(expected, key=lambda k: (-k[0].real, k[1]))
    expect_close([got[k] for k in keys], [expected[k] for k in keys], rtol=1e-8, atol=1e-10,
                 what="coefficients, ordered by decreasing pole, then increasing power",
                 inputs=inputs,
                 hint="c_k = 1/(m-k)! d^(m-k)/ds^(m-k) [(s - p)^m F(s)] at s = p; keep den's leading coefficient.")


@check("residues", points=2, timeout=30)
def test_residues_public(student, rng):
    _check_residues(student, [1], [1, 2, 1, 0])            # the notes' example, 1/(s (s + 1)^2)
    _check_residues(student, *_rational_function(rng, [2, 1]))
    _check_residues(student, *_rational_function(rng, [3, 1]))      # a triple pole: (m - k)! is no longer 1


@check("residues", points=3, hidden=True, timeout=30)
def test_residues_hidden(student, rng):
    _check_residues(student, *_rational_function(rng, [3, 1]))
    _check_residues(student, *_rational_function(rng, [1, 1, 2]))
    _check_residues(student, *_rational_function(rng, [1, 1]))


# ---------------------------------------------------------------------------------------------
# D. the arm's step response in the s domain and in time
# ---------------------------------------------------------------------------------------------

def _arm_cases(rng):
    """(K, a) exact: underdamped, critically damped and overdamped, every pole rational.

    The poles are -a/2 +- sqrt(a^2/4 - K); K = a^2/4 + w^2 (underdamped) or a^2/4 - d^2 (overdamped)
    with w, d rational multiples of a/2 keeps the square root rational. sympy inverts such a loop in
    about 30 ms; with a surd in the poles (sqrt(15), say) it takes 130-170 ms of the student's time.
    The damping ratios span the same ranges as draws of K/(a^2/4) in [2, 6] and [1/4, 3/4] did.
    """
    a = _rational(rng, 1, 4, 2)
    w = a / 2 * sympy.Rational(int(rng.integers(4, 10)), 4)    # w/(a/2) in [1, 9/4]: zeta in [0.41, 0.71]
    d = a / 2 * sympy.Rational(int(rng.integers(4, 8)), 8)     # d/(a/2) in [1/2, 7/8]: zeta in [1.15, 2.07]
    return [(a**2 / 4 + w**2, a), (a**2 / 4, a), (a**2 / 4 - d**2, a)]


def _arm_transform(K, a):
    return K / (s * (s**2 + a * s + K))


def _check_arm_transform(student, K, a):
    inputs = {"K": K, "a": a}
    got = student.call("arm_step_transform", K, a)
    _expect_same_function(got, _arm_transform(K, a), "s", [0.5, 2.0, 1.0 + 1.0j], "Theta_act(s) for a unit step",
                          inputs, hint="Theta_act(s) = (1/s) * K/(s (s + a) + K).")


@check("arm_step_transform", points=1)
def test_arm_transform_public(student, rng):
    _check_arm_transform(student, 1, 2)                    # the notes' example
    K, a = _arm_cases(rng)[0]
    _check_arm_transform(student, K, a)


@check("arm_step_transform", points=1, hidden=True)
def test_arm_transform_hidden(student, rng):
    for K, a in _arm_cases(rng):
        _check_arm_transform(student, K, a)


def _check_arm_response(student, K, a):
    inputs = {"K": K, "a": a}
    got = student.call("arm_step_response", K, a)
    times = [0.25, 1.0, 2.5, 6.0]
    _expect_same_function(got, _numeric_inverse(_arm_transform(K, a), times), "t", times,
                          "theta_act(t) after a unit step", inputs,
                          hint="Invert (1/s) K/(s^2 + a s + K): the response starts at 0 and tends to 1.")


@check("arm_step_response", points=2, timeout=30)
def test_arm_response_public(student, rng):
    _check_arm_response(student, 1, 2)
    K, a = _arm_cases(rng)[0]
    _check_arm_response(student, K, a)


@check("arm_step_response", points=2, hidden=True, timeout=30)
def test_arm_response_hidden(student, rng):
    for K, a in _arm_cases(rng):
        _check_arm_response(student, K, a)


# ---------------------------------------------------------------------------------------------
# E. initial and final values
# ---------------------------------------------------------------------------------------------

def _value_cases(rng):
    """``[(F, f(0+), final value or None)]``; the values are written in closed form for each shape."""
    p, q = _rational(rng, 1, 3), _rational(rng, 4, 6)
    c, z = int(rng.integers(2, 9)), _rational(rng, 1, 4)
    w = int(rng.integers(1, 4))
    return [
        (c * (s + z) / (s * (s + p) * (s + q)), 0, c * z / (p * q)),   # settles at c z/(p q) (not 1), starts at 0
        ((c * s + z) / ((s + p) * (s + q)), c, 0),                     # starts at c, decays to 0
        (c / (s * (s**2 + w**2)), 0, None),                            # oscillates: no final value
        (c / (s * (s - p)), 0, None),                                  # grows: no final value
        (c / (s**2 * (s + p)), 0, None),                               # a double pole at s = 0: a ramp
    ]


def _check_values(student, F, initial, final):
    inputs = {"F": F}
    got = student.call("initial_final_values", F)
    if not (isinstance(got, (tuple, list)) and len(got) == 2):
        fail(f"expected a pair (initial, final), got {type(got).__name__}", what="initial and final values",
             inputs=inputs)
    try:
        got_initial = complex(sympy.N(got[0]))
    except (TypeError, ValueError):
        fail(f"the initial value must be a number, got {got[0]!r}", what="initial value f(0+)", inputs=inputs)
    expect_close(got_initial, complex(initial), rtol=1e-9, atol=1e-12, what="initial value f(0+)", inputs=inputs,
                 hint="f(0+) = lim s F(s) as s -> infinity.")
    if final is None:
        expect_equal(got[1], None, what="final value (None when the final-value theorem does not apply)",
                     inputs=inputs, hint="Check the poles of s F(s) first: any with real part >= 0 means no limit.")
        return
    if got[1] is None:
        fail("returned None, but every pole of s F(s) is in the left half-plane, so the theorem applies",
             what="final value", inputs=inputs)
    try:
        got_final = complex(sympy.N(got[1]))
    except (TypeError, ValueError):
        fail(f"the final value must be a number or None, got {got[1]!r}", what="final value", inputs=inputs)
    expect_close(got_final, complex(final), rtol=1e-9, atol=1e-12, what="final value lim f(t), t -> infinity",
                 inputs=inputs, hint="lim s F(s) as s -> 0.")


@check("initial_final_values", points=2, timeout=30)
def test_values_public(student, rng):
    _check_values(student, 1 / (s * (s + 1) ** 2), 0, 1)
    cases = _value_cases(rng)
    _check_values(student, *cases[1])
    _check_values(student, *cases[2])


@check("initial_final_values", points=2, hidden=True, timeout=30)
def test_values_hidden(student, rng):
    for case in _value_cases(rng):
        _check_values(student, *case)
