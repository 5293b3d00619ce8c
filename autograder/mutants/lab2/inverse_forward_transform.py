"""Mutant: applies the forward transform again instead of the inverse."""
MUTATES = "inverse"

import sympy

t = sympy.Symbol("t", nonnegative=True)
s = sympy.Symbol("s")

def inverse(F):
    return sympy.laplace_transform(F, s, t, noconds=True)
