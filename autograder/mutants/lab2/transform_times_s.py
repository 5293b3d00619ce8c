"""Mutant: returns s F(s) (the quantity of the limit theorems) instead of F(s)."""
MUTATES = "transform"
import sympy

t = sympy.Symbol("t", nonnegative=True)
s = sympy.Symbol("s")


def transform(f):
    return s * sympy.laplace_transform(f, t, s, noconds=True)
