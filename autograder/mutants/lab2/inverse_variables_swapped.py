"""Mutant: passes the variables in the wrong order, inverse_laplace_transform(F, t, s)."""
MUTATES = "inverse"

import sympy

t = sympy.Symbol("t", nonnegative=True)
s = sympy.Symbol("s")

def inverse(F):
    return sympy.inverse_laplace_transform(F, t, s)
