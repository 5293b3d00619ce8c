"""Laplace pairs, theorems and partial fractions against sympy, scipy.signal.residue and a
numerical Laplace integral."""
import math

import numpy as np
import pytest
import scipy.signal
import sympy as sp
from scipy.integrate import quad

from course.models import laplace as lp
from course.models.laplace import s, t

PARAMS = {"a": 1.5, "omega": 2.0, "n": 3}


@pytest.mark.parametrize("pair", lp.TRANSFORM_PAIRS[1:], ids=lambda p: p.name)
def test_pair_matches_numeric_integral(pair):
    f, F = pair.subs(**PARAMS)
    f_num = sp.lambdify(t, f.subs(sp.Heaviside(t), 1), "math")
    s_value = 4.0  # right of every abscissa of convergence in the table (largest is a = 1.5)
    # a finite upper limit: the integrand has decayed below 1e-50 by t = 60, and sinh overflows beyond
    integral, _ = quad(lambda x: f_num(x) * math.exp(-s_value * x), 0, 60.0, limit=200)
    assert integral == pytest.approx(float(F.subs(s, s_value)), rel=1e-8)


def test_impulse_pair_by_sifting():
    # A narrowing rectangle of unit area: its transform (1 - e^-se)/(s e) tends to 1.
    assert lp.pair("unit impulse").F == 1
    eps, sigma = sp.symbols("epsilon sigma", positive=True)
    rect = sp.integrate(sp.exp(-sigma * t) / eps, (t, 0, eps))
    assert sp.limit(rect, eps, 0) == 1


@pytest.mark.parametrize("pair", lp.TRANSFORM_PAIRS, ids=lambda p: p.name)
def test_pair_matches_sympy_transform(pair):
    f, F = pair.subs(**PARAMS)
    assert sp.simplify(lp.laplace_transform(f) - F) == 0


FUNCTIONS = [sp.sin(3 * t), t**2 * sp.exp(-t), sp.exp(-2 * t) * sp.cos(t), t + 1]


@pytest.mark.parametrize("theorem", lp.THEOREMS, ids=lambda th: th.name)
@pytest.mark.parametrize("f", FUNCTIONS, ids=str)
def test_theorems_hold(theorem, f):
    assert theorem.check(f)


def test_theorem_check_can_fail():
    # A "derivative theorem" that forgets f(0+) is rejected for a function with f(0) != 0.
    lhs, rhs = lp.THEOREMS[0].sides(sp.cos(t))
    assert sp.simplify(lhs - (rhs + 1)) != 0 and not sp.simplify(lhs - s * lp.laplace_transform(sp.cos(t))) == 0


def test_derivative_theorem_numerically():
    f = sp.exp(-t) * sp.cos(2 * t)
    df = sp.lambdify(t, sp.diff(f, t), "math")
    s_value = 1.3
    lhs, _ = quad(lambda x: df(x) * math.exp(-s_value * x), 0, np.inf)
    F = lp.laplace_transform(f)
    assert lhs == pytest.approx(float(s_value * F.subs(s, s_value) - f.subs(t, 0)), rel=1e-9)


RATIONALS = [
    ([1], [1, 2, 1, 0]),                     # the notes' example: 1/(s (s+1)^2)
    ([2, 3], [1, 6, 12, 8]),                 # (2s+3)/(s+2)^3
    ([1, 0, 1], [1, 3, 3, 1, 0, 0]),         # (s^2+1)/(s^2 (s+1)^3)
    ([4], [1, 1, 4, 0]),                     # complex pair plus integrator
    ([1, 2], [1, 4, 8, 8, 4]),               # (s+2)/(s^2+2s+2)^2: repeated complex pair
    ([3, 0, 0, 1], [1, 3, 2]),               # improper: polynomial part
]


@pytest.mark.parametrize("num,den", RATIONALS)
def test_partial_fractions_match_scipy_residue(num, den):
    pf = lp.partial_fractions(num, den)
    # roots of a triple pole scatter by ~eps^(1/3) numerically: group them generously
    r, p, k = scipy.signal.residue(num, den, tol=1e-3)
    ours = [(complex(sp.N(term.pole)), term.power, complex(sp.N(term.coefficient))) for term in pf.terms]
    # scipy lists a repeated pole once per power, in increasing power
    theirs, seen = [], {}
    for res, pole in zip(r, p):
        key = min(seen, key=lambda q: abs(q - pole), default=None)
        if key is None or abs(key - pole) > 1e-3:
            key = pole
        seen[key] = seen.get(key, 0) + 1
        theirs.append((key, seen[key], res))
    theirs = [(pole, power, res) for pole, power, res in theirs if abs(res) > 1e-9]
    theirs.sort(key=lambda x: (x[0].real, x[0].imag, x[1]))
    ours.sort(key=lambda x: (x[0].real, x[0].imag, x[1]))
    assert len(ours) == len(theirs)
    for (p1, m1, c1), (p2, m2, c2) in zip(ours, theirs):
        assert abs(p1 - p2) < 1e-4 and m1 == m2 and abs(c1 - c2) < 1e-4 * max(1, abs(c2))
    direct = [float(c) for c in sp.Poly(pf.direct, s).all_coeffs()] if pf.direct != 0 else []
    np.testing.assert_allclose(direct, k, atol=1e-9)


@pytest.mark.parametrize("num,den", RATIONALS)
def test_partial_fraction_sum_reassembles(num, den):
    pf = lp.partial_fractions(num, den)
    F = sp.Poly(num, s).as_expr() / sp.Poly(den, s).as_expr()
    assert sp.simplify(pf.expr - F) == 0


@pytest.mark.parametrize("num,den", RATIONALS[:5])
def test_inverse_transforms_back_to_F(num, den):
    F = sp.Poly(num, s).as_expr() / sp.Poly(den, s).as_expr()
    assert sp.simplify(lp.laplace_transform(lp.inverse_laplace(F)) - F) == 0


@pytest.mark.parametrize("num,den", RATIONALS[:4])
def test_inverse_matches_sympy_inverse_transform(num, den):
    F = sp.Poly(num, s).as_expr() / sp.Poly(den, s).as_expr()
    ours = lp.inverse_laplace(F)
    assert ours.is_real is not False and not ours.has(sp.I)
    theirs = sp.inverse_laplace_transform(F, s, sp.Symbol("tt", positive=True)).subs(sp.Symbol("tt", positive=True), t)
    for value in [0.1, 0.7, 2.0, 5.0]:
        expected = complex(sp.N(theirs.subs(t, value)))  # sympy leaves I in some results; it cancels
        assert abs(expected.imag) < 1e-12
        assert float(ours.subs(t, value)) == pytest.approx(expected.real, rel=1e-9, abs=1e-12)


def test_inverse_transform_of_the_table():
    for pair in lp.TRANSFORM_PAIRS[2:]:
        f, F = pair.subs(a=sp.Rational(3, 2), omega=2, n=3)
        assert sp.simplify(lp.inverse_laplace(F) - f) == 0, pair.name


def test_inverse_of_non_rational_uses_sympy():
    f = lp.inverse_laplace(sp.exp(-2 * s) / (s + 1))
    assert float(f.subs(t, 1.0)) == 0.0 and float(f.subs(t, 3.0)) == pytest.approx(math.exp(-1.0))


@pytest.mark.parametrize("num,den", [([1], [1, 2, 1, 0]), ([4], [1, 1, 4, 0]), ([2, 3], [1, 6, 12, 8])])
def test_initial_and_final_value_match_time_function(num, den):
    F = sp.Poly(num, s).as_expr() / sp.Poly(den, s).as_expr()
    f = sp.inverse_laplace_transform(F, s, t).subs(sp.Heaviside(t), 1)
    assert lp.initial_value(F) == sp.limit(f, t, 0, "+")
    assert lp.final_value(F) == sp.limit(f, t, sp.oo)


@pytest.mark.parametrize("F", [1 / (s - 1), 1 / (s**2 + 4), 1 / s**2])
def test_final_value_refuses_when_theorem_does_not_apply(F):
    with pytest.raises(ValueError, match="does not apply"):
        lp.final_value(F)


def test_notes_example_step_response_of_arm():
    # K = 1, a = 2: Theta(s) = (1/s) * K/(s^2 + a s + K); built here from the definition.
    K, a = 1, 2
    Theta = sp.cancel((1 / s) * K / (s * (s + a) + K))
    assert sp.factor(sp.fraction(Theta)[1]) == s * (s + 1) ** 2
    pf = lp.partial_fractions(*[sp.Poly(x, s).all_coeffs() for x in sp.fraction(Theta)])
    assert [(int(p), m, int(c)) for p, m, c in pf.as_list()] == [(0, 1, 1), (-1, 1, -1), (-1, 2, -1)]
    assert sp.simplify(lp.inverse_laplace(Theta) - (1 - sp.exp(-t) - t * sp.exp(-t))) == 0


def test_repeated_unsolvable_denominator_is_refused():
    with pytest.raises(ValueError, match="closed form"):
        lp.partial_fractions([1], [1, 0, 1, 1])
