"""Alternative: the transform taken as the first element of laplace_transform's (F, a, conditions) tuple."""
ALTERNATIVE = "transform"
import sympy

t = sympy.Symbol("t", nonnegative=True)
s = sympy.Symbol("s")


def transform(f):
    return sympy.laplace_transform(f, t, s)[0]
