"""Mutant: applies the final-value theorem without checking the poles of s F(s)."""
MUTATES = "initial_final_values"

import sympy

t = sympy.Symbol("t", nonnegative=True)
s = sympy.Symbol("s")

def initial_final_values(F):
    sF = sympy.cancel(s * F)
    initial = sympy.limit(sF, s, sympy.oo)
    # no check of the poles
    return initial, sympy.limit(sF, s, 0)
