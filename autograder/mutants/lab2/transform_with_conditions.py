"""Mutant: keeps the convergence conditions, so a tuple comes back."""
MUTATES = "transform"

import sympy

t = sympy.Symbol("t", nonnegative=True)
s = sympy.Symbol("s")

def transform(f):
    return sympy.laplace_transform(f, t, s)
