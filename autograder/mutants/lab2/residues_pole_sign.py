"""Mutant: a factor (s + p) read as a pole at +p (the sign convention of (s - p) flipped)."""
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
            c = sympy.diff(reduced, s, m - k).subs(s, p) / sympy.factorial(m - k)
            terms.append((-p, k, sympy.simplify(c)))
    return terms
