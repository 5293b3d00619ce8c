"""Mutant: inverts F(s)/s (the step response of F) instead of F(s)."""
MUTATES = "inverse"
import sympy

t = sympy.Symbol("t", nonnegative=True)
s = sympy.Symbol("s")


def inverse(F):
    return sympy.inverse_laplace_transform(F / s, s, t)
