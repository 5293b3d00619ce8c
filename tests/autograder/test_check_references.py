"""The checks' own closed-form or numerical references agree with course.models (an independent method).

Lab 2's checks compute expected values without sympy's transforms (for speed); here they are
compared with course.models.laplace on many draws, so a fast reference cannot silently be wrong.
"""
import numpy as np
import pytest
import sympy

from autograder.checks import lab2
from course.models import laplace as lp

s, t = lab2.s, lab2.t


@pytest.mark.parametrize("seed", range(6))
def test_lab2_table_transforms_match_sympy(seed):
    rng = np.random.default_rng(seed)
    for _ in range(4):
        f, sigma, F = lab2._time_function(rng)
        reference = lp.laplace_transform(f)
        for point in (sigma + 1.5, sigma + 2.0 + 1.0j):
            assert complex(sympy.N(F.subs(s, point))) == pytest.approx(complex(sympy.N(reference.subs(s, point))),
                                                                       rel=1e-10)


@pytest.mark.parametrize("seed", range(4))
def test_lab2_numeric_inverse_matches_sympy(seed):
    rng = np.random.default_rng(seed)
    cases = [lab2._transform_function(rng) for _ in range(3)]
    cases += [lab2._arm_transform(K, a) for K, a in lab2._arm_cases(rng)]
    times = [0.3, 1.1, 2.7]
    for F in cases:
        reference = lp.inverse_laplace(F)
        want = [complex(sympy.N(reference.subs(t, x))) for x in times]
        np.testing.assert_allclose(lab2._numeric_inverse(F, times), want, rtol=1e-9, atol=1e-12)


@pytest.mark.parametrize("multiplicities", [[2, 1], [3, 1], [1, 1, 2], [1, 1]])
def test_lab2_partial_fractions_match_sympy(multiplicities):
    rng = np.random.default_rng(len(multiplicities) * 10 + multiplicities[0])
    for _ in range(3):
        num, den = lab2._rational_function(rng, multiplicities)
        got = lab2._partial_fraction_terms(num, den)
        want = lab2._as_term_dict(lp.partial_fractions(num, den).as_list(), "terms", {})
        assert set(got) == set(want)
        for key in want:
            assert got[key] == pytest.approx(want[key], rel=1e-9, abs=1e-12)


@pytest.mark.parametrize("seed", range(4))
def test_lab2_initial_and_final_values_match_sympy(seed):
    for F, initial, final in lab2._value_cases(np.random.default_rng(seed)):
        assert sympy.simplify(lp.initial_value(F) - initial) == 0
        try:
            reference = lp.final_value(F)
        except ValueError:
            reference = None
        assert (reference is None) == (final is None)
        if final is not None:
            assert sympy.simplify(reference - final) == 0


@pytest.mark.parametrize("seed", range(8))
def test_lab2_arm_cases_are_under_critical_over_with_rational_poles(seed):
    # rational poles keep the student's sympy inverse cheap; the three regimes must stay what they say
    regimes = []
    for K, a in lab2._arm_cases(np.random.default_rng(seed)):
        assert K > 0 and a > 0
        discriminant = a**2 - 4 * K
        regimes.append(sympy.sign(discriminant))
        for pole in sympy.roots(sympy.Poly([1, a, K], s)):
            assert sympy.re(pole).is_Rational and sympy.im(pole).is_Rational
    assert regimes == [-1, 0, 1]


def test_lab2_values_at_positive_times_match_the_general_evaluation():
    # Heaviside(t) is replaced by 1 at points > 0; the values equal those of substitution and N
    other = sympy.Symbol("t")          # a student's own t, without the nonnegative assumption
    exprs = [3 * sympy.Heaviside(t) * sympy.exp(-t) - sympy.Heaviside(t), sympy.Heaviside(other) * sympy.cos(other),
             t * sympy.Heaviside(t - 1), sympy.Heaviside(t, 0) * t**2, sympy.Heaviside(t) ** 2 * sympy.sin(t),
             sympy.Heaviside(-t) + t]
    points = [0.3, 1.1, 2.7]
    for expr in exprs:
        (x,) = expr.free_symbols
        want = [complex(sympy.N(expr.subs(x, p))) for p in points]
        np.testing.assert_allclose(lab2._values(expr, "t", points, "f(t)", {}), want, rtol=1e-12, atol=1e-15)


def test_lab2_cached_references_cannot_be_changed_by_a_caller():
    F = 1 / (s * (s + 1) ** 2)
    first = lab2._numeric_inverse(F, [0.3, 1.1])
    with pytest.raises(ValueError):
        first[0] = 0.0
    terms = lab2._partial_fraction_terms([1], [1, 2, 1, 0])
    terms.clear()
    assert lab2._partial_fraction_terms([1], [1, 2, 1, 0]) == lab2._partial_fraction_terms([1], [1, 2, 1, 0]) != {}
    values = lab2._expected_values(3 / ((s + 2) ** 2 + 9), "s", (1.5, 2.0 + 1.0j))
    assert not values.flags.writeable
