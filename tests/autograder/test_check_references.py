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
