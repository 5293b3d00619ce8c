"""Mutant: only poles with Re p > 0 block the theorem, so poles on the imaginary axis slip through."""
MUTATES = "initial_final_values"
import sympy

s = sympy.Symbol("s")


def initial_final_values(F):
    sF = sympy.cancel(s * F)
    initial = sympy.limit(sF, s, sympy.oo)
    poles = sympy.Poly(sympy.fraction(sF)[1], s).all_roots()
    if any(sympy.re(p) > 0 for p in poles):
        return initial, None
    return initial, sympy.limit(sF, s, 0)
