"""Mutant: the final-value condition tested on the poles of F(s) instead of s F(s) (a step's pole at 0 rejects it)."""
MUTATES = "initial_final_values"
import sympy

s = sympy.Symbol("s")


def initial_final_values(F):
    sF = sympy.cancel(s * F)
    initial = sympy.limit(sF, s, sympy.oo)
    poles = sympy.Poly(sympy.fraction(sympy.cancel(F))[1], s).all_roots()
    if any(sympy.re(p) >= 0 for p in poles):
        return initial, None
    return initial, sympy.limit(sF, s, 0)
