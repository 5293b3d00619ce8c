"""Mutant: divides by (k - 1)! instead of (m - k)! (the same for double poles, wrong for triple ones)."""
MUTATES = "residues"
import sympy

s = sympy.Symbol("s")


def residues(num, den):
    N = sympy.Poly(num, s).as_expr()
    D = sympy.Poly(den, s)
    roots = sympy.roots(D)
    terms = []
    for p, m in roots.items():
        others = sympy.Mul(*[(s - q) ** roots[q] for q in roots if q != p])
        reduced = N / (D.LC() * others)
        for k in range(1, m + 1):
            c = sympy.diff(reduced, s, m - k).subs(s, p) / sympy.factorial(k - 1)
            terms.append((p, k, sympy.simplify(c)))
    return terms
