"""Mutant: passes the variables in the wrong order, laplace_transform(f, s, t)."""
MUTATES = "transform"

import sympy

t = sympy.Symbol("t", nonnegative=True)
s = sympy.Symbol("s")

def transform(f):
    return sympy.laplace_transform(f, s, t, noconds=True)
