"""Mutant: integrates f(t) exp(+s t) instead of f(t) exp(-s t)."""
MUTATES = "transform"

import sympy

t = sympy.Symbol("t", nonnegative=True)
s = sympy.Symbol("s")

def transform(f):
    return sympy.integrate(f * sympy.exp(s * t), (t, 0, sympy.oo), conds="none")
