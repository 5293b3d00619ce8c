"""Mutant: takes the final value as lim F(s) at s -> 0, without the factor s."""
MUTATES = "initial_final_values"

import sympy

t = sympy.Symbol("t", nonnegative=True)
s = sympy.Symbol("s")

def initial_final_values(F):
    sF = sympy.cancel(s * F)
    initial = sympy.limit(sF, s, sympy.oo)
    if any(sympy.re(p) >= 0 for p in sympy.Poly(sympy.fraction(sF)[1], s).all_roots()):
        return initial, None
    return initial, sympy.limit(F, s, 0)
