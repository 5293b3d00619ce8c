"""Mutant: swaps the limits: initial from s -> 0 and final from s -> oo."""
MUTATES = "initial_final_values"

import sympy

t = sympy.Symbol("t", nonnegative=True)
s = sympy.Symbol("s")

def initial_final_values(F):
    sF = sympy.cancel(s * F)
    initial = sympy.limit(sF, s, 0)
    if any(sympy.re(p) >= 0 for p in sympy.Poly(sympy.fraction(sF)[1], s).all_roots()):
        return initial, None
    return initial, sympy.limit(sF, s, sympy.oo)
