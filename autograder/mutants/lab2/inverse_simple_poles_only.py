"""Mutant: sums N(p)/D'(p) exp(p t) over the poles, as if none were repeated."""
MUTATES = "inverse"

import sympy

t = sympy.Symbol("t", nonnegative=True)
s = sympy.Symbol("s")

def inverse(F):
    N, D = sympy.fraction(sympy.cancel(F))
    dD = sympy.diff(D, s)
    return sum(N.subs(s, p) / dD.subs(s, p) * sympy.exp(p * t) for p in sympy.roots(sympy.Poly(D, s)))
