"""Mutant: a pole of s F(s) at exactly s = 0 is not counted (only the other poles are tested)."""
MUTATES = "initial_final_values"
import sympy

s = sympy.Symbol("s")


def initial_final_values(F):
    sF = sympy.cancel(s * F)
    initial = sympy.limit(sF, s, sympy.oo)
    poles = [p for p in sympy.Poly(sympy.fraction(sF)[1], s).all_roots() if p != 0]
    if any(sympy.re(p) >= 0 for p in poles):
        return initial, None
    return initial, sympy.limit(sF, s, 0)
