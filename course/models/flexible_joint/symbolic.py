"""The flexible joint's closed-loop characteristic polynomial and its gain Jacobian, derived with sympy.
"""
from __future__ import annotations

from functools import lru_cache

import numpy as np
import sympy as sp

__all__ = [
    "characteristic_polynomial_coefficients",
    "identification_jacobian_symbolic",
]


@lru_cache(maxsize=None)
def _symbolic_closed_loop(convention):
    m, b, k, d_q, d_theta, s = sp.symbols("m b k d_q d_theta s", positive=True)
    gains = sp.symbols("K1:5")
    A = sp.Matrix([[0, 1, 0, 0], [-k / m, -d_q / m, k / m, 0], [0, 0, 0, 1], [k / b, 0, -k / b, -d_theta / b]])
    B = sp.Matrix([0, 0, 0, 1 / b])
    sign = -1 if convention == "u=-Kx" else 1
    closed = A + sign * B * sp.Matrix([gains])
    poly = sp.Poly(sp.expand((s * sp.eye(4) - closed).det()), s)
    coeffs = [sp.cancel(c) for c in reversed(poly.all_coeffs())]  # ascending: c0 ... c4 (= 1)
    return (m, b, k, d_q, d_theta), gains, coeffs[:4]


def characteristic_polynomial_coefficients(gains=None, params=None, convention="u=-Kx"):
    """Coefficients of the closed-loop characteristic polynomial, derived symbolically with sympy.

    ``det(s I - A_cl) = s^4 + c3 s^3 + c2 s^2 + c1 s + c0``, with ``A_cl = A - B K`` (kit
    convention) or ``A + B alpha`` (``convention="u=+alpha x"``, the thesis's eq. 12.12).

    Parameters
    ----------
    gains : sequence of 4 numbers or sympy expressions, optional
        The feedback gains; symbols ``K1 ... K4`` when omitted.
    params : dict, optional
        Values for ``m, b, k, d_q, d_theta`` (keys as in :data:`TABLE_12_1`); symbols when omitted.
    convention : {"u=-Kx", "u=+alpha x"}
        Sign of the feedback.

    Returns
    -------
    list of sympy.Expr
        ``[c0, c1, c2, c3]`` (ascending powers of s).

    Examples
    --------
    >>> c = characteristic_polynomial_coefficients()
    >>> c[3]
    K4/b + d_q/m + d_theta/b
    >>> c0 = characteristic_polynomial_coefficients(convention="u=+alpha x")[0]
    >>> sp.factor(c0)
    -k*(K1 + K3)/(b*m)
    """
    if convention not in ("u=-Kx", "u=+alpha x"):
        raise ValueError(f"convention must be 'u=-Kx' or 'u=+alpha x', got {convention!r}")
    symbols, gain_symbols, coeffs = _symbolic_closed_loop(convention)
    subs = {}
    if gains is not None:
        gains = list(np.asarray(gains, dtype=object).reshape(-1))
        if len(gains) != 4:
            raise ValueError(f"expected 4 gains, got {len(gains)}")
        subs.update(dict(zip(gain_symbols, gains)))
    if params is not None:
        names = ("m", "b", "k", "d_q", "d_theta")
        subs.update({sym: params[name] for sym, name in zip(symbols, names)})
    return [sp.expand(c.subs(subs)) if subs else sp.expand(c) for c in coeffs]


def identification_jacobian_symbolic(convention="u=-Kx"):
    """Jacobian of the characteristic coefficients with respect to the gains, from sympy.

    The coefficients are affine in the gains, so this matrix is the ``J`` of the linear system
    ``J gamma = mu`` (the thesis's eq. 12.16 for ``convention="u=+alpha x"``).

    Parameters
    ----------
    convention : {"u=-Kx", "u=+alpha x"}

    Returns
    -------
    sympy.Matrix, shape (4, 4)
        Row i holds the derivatives of ``c_i`` (ascending powers).

    Examples
    --------
    >>> J = identification_jacobian_symbolic()
    >>> sp.factor(J.det())
    k**2/(b**4*m**2)
    """
    _, gain_symbols, _ = _symbolic_closed_loop(convention)
    coeffs = characteristic_polynomial_coefficients(convention=convention)
    return sp.Matrix(coeffs).jacobian(sp.Matrix(gain_symbols))
