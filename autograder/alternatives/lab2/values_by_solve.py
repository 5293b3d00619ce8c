"""Alternative: the poles of s F(s) from sympy.solve, limits with sympy.limit, returned as a list [initial, final]."""
ALTERNATIVE = "initial_final_values"
import sympy

s = sympy.Symbol("s")


def initial_final_values(F):
    sF = sympy.simplify(s * F)
    denominator = sympy.denom(sympy.together(sF))
    poles = sympy.solve(denominator, s)
    initial = sympy.limit(sF, s, sympy.oo)
    final = None if any(sympy.re(p) >= 0 for p in poles) else sympy.limit(sF, s, 0)
    return [initial, final]
