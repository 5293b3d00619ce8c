"""Alternative: c_k = Res[F(s) (s - p)^(k-1), p] with sympy.residue, poles from sympy.Poly.all_roots."""
ALTERNATIVE = "residues"
import sympy

s = sympy.Symbol("s")


def residues(num, den):
    F = sympy.Poly(num, s).as_expr() / sympy.Poly(den, s).as_expr()
    terms = []
    for p, m in sympy.roots(sympy.Poly(den, s)).items():
        for k in range(1, m + 1):
            terms.append((p, k, sympy.residue(F * (s - p) ** (k - 1), s, p)))
    return terms
