"""Mutant: keeps only the highest power of each repeated pole."""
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
        reduced = N / (D.LC() * sympy.Mul(*[(s - q) ** roots[q] for q in roots if q != p]))
        for k in [m]:
            c = reduced.subs(s, p)
            terms.append((p, k, sympy.simplify(c)))
    return terms
