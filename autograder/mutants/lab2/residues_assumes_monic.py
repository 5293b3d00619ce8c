"""Mutant: drops the leading coefficient of the denominator (assumes it is monic)."""
MUTATES = "residues"

import sympy

t = sympy.Symbol("t", nonnegative=True)
s = sympy.Symbol("s")

def residues(num, den):
    N = sympy.Poly(num, s).as_expr()
    D = sympy.Poly(den, s)
    roots = sympy.roots(D)
    terms = []
    for p, m in roots.items():
        reduced = N / (sympy.Mul(*[(s - q) ** roots[q] for q in roots if q != p]))
        for k in range(1, m + 1):
            c = sympy.diff(reduced, s, m - k).subs(s, p) / sympy.factorial(m - k)
            terms.append((p, k, sympy.simplify(c)))
    return terms
