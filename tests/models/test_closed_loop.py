"""Closed-loop algebra against python-control's feedback() and sympy's block-diagram reduction."""
import control
import numpy as np
import pytest
import sympy as sp

from course.models import closed_loop as cl

S = sp.Symbol("s")

# (G, H) pairs as (num, den); some with a dynamic H, one with a pole-zero cancellation in GH.
LOOPS = [
    (([1.0], [1.0, 2.0, 0.0]), 1),
    (([2.0, 1.0], [1.0, 3.0, 2.0, 0.0]), ([1.0], [0.1, 1.0])),
    (([5.0], [1.0, 1.0]), ([1.0, 2.0], [1.0, 4.0])),
    (([1.0, 1.0], [1.0, -1.0, 6.0]), ([3.0], [1.0, 1.0])),
    (([0.5], [2.0, 1.0, 0.0, 0.0]), ([1.0, 0.5], [1.0])),
]


def _poly(coeffs):
    return sum(sp.nsimplify(c) * S**k for k, c in enumerate(reversed(list(coeffs))))


def _sympy_tf(system):
    if system == 1:
        return sp.Integer(1)
    num, den = system
    return _poly(num) / _poly(den)


def _tf(system):
    return control.tf(*system) if system != 1 else control.tf([1.0], [1.0])


@pytest.mark.parametrize("G,H", LOOPS)
@pytest.mark.parametrize("positive", [False, True])
def test_closed_loop_matches_control_feedback(G, H, positive):
    ours = cl.closed_loop(G, H, positive=positive)
    theirs = control.feedback(_tf(G), _tf(H), sign=1 if positive else -1)
    w = np.logspace(-2, 2, 41)
    np.testing.assert_allclose(ours(1j * w), theirs(1j * w), rtol=1e-9, atol=1e-12)


@pytest.mark.parametrize("G,H", LOOPS)
def test_closed_loop_matches_sympy_block_algebra(G, H):
    # Solve C = G E, B = H C, E = R - B for C/R symbolically, as in the derivation.
    C, E, B, R = sp.symbols("C E B R")
    g, h = _sympy_tf(G), _sympy_tf(H)
    sol = sp.solve([sp.Eq(C, g * E), sp.Eq(B, h * C), sp.Eq(E, R - B)], [C, E, B], dict=True)[0]
    expected = sp.cancel(sol[C] / R)
    T = cl.closed_loop(G, H)
    got = _poly(T.num[0][0]) / _poly(T.den[0][0])
    assert sp.simplify(sp.nsimplify(got) - expected) == 0


@pytest.mark.parametrize("G,H", LOOPS)
@pytest.mark.parametrize("positive", [False, True])
def test_characteristic_polynomial_is_numerator_of_one_plus_GH(G, H, positive):
    g, h = _sympy_tf(G), _sympy_tf(H)
    den_g = _poly(G[1])
    den_h = sp.Integer(1) if H == 1 else _poly(H[1])
    got = cl.characteristic_polynomial(G, H, positive=positive)
    # p(s) / (dG dH) must equal 1 + GH (1 - GH for positive feedback) as rational functions ...
    one_plus = 1 - g * h if positive else 1 + g * h
    assert sp.simplify(sp.nsimplify(_poly(got)) / (den_g * den_h) - one_plus) == 0
    # ... and no factor may be cancelled: its degree is that of dG dH (GH strictly proper here)
    assert len(got) - 1 == sp.degree(den_g * den_h, S)


@pytest.mark.parametrize("G,H", LOOPS)
def test_poles_match_control_poles_and_are_sorted(G, H):
    poles = cl.closed_loop_poles(G, H)
    expected = control.feedback(_tf(G), _tf(H)).poles()
    np.testing.assert_allclose(np.sort_complex(poles), np.sort_complex(expected), atol=1e-8)
    assert np.all(np.diff(poles.real) <= 1e-12)


def test_cancelled_pole_is_kept_as_a_mode():
    # G = (s - 1)/((s - 1)(s + 2)): the unstable pole at s = 1 is hidden from C/R but stays in the loop.
    G = ([1.0, -1.0], [1.0, 1.0, -2.0])
    assert np.any(np.isclose(cl.closed_loop_poles(G), 1.0))
    assert not cl.is_stable(G)


def test_accepts_transfer_function_number_and_statespace():
    G = control.tf([1.0], [1.0, 2.0, 0.0])
    same = [cl.closed_loop(G), cl.closed_loop(([1], [1, 2, 0])), cl.closed_loop(control.tf2ss(G))]
    for T in same[1:]:
        np.testing.assert_allclose(T(1j), same[0](1j))
    np.testing.assert_allclose(cl.closed_loop(4.0)(0.0), 0.8)  # static gain 4 -> 4/5


def test_error_transfer_plus_closed_loop_is_one_with_unity_feedback():
    G = ([2.0, 1.0], [1.0, 3.0, 2.0, 0.0])
    total = control.parallel(cl.error_transfer(G), cl.closed_loop(G))
    w = np.logspace(-1, 1, 9)
    np.testing.assert_allclose(total(1j * w), 1.0, atol=1e-10)


def test_stability_of_positive_and_negative_feedback_of_arm():
    G = ([1.0], [1.0, 2.0, 0.0])
    assert cl.is_stable(G) and not cl.is_stable(G, positive=True)


def test_bad_inputs_say_what_was_expected():
    with pytest.raises(TypeError, match="TransferFunction"):
        cl.closed_loop("not a system")
    with pytest.raises(ZeroDivisionError):
        cl.closed_loop(([1.0], [0.0]))
    with pytest.raises(ValueError, match="SISO"):
        cl.closed_loop(control.tf([[[1]], [[1]]], [[[1, 1]], [[1, 2]]]))
