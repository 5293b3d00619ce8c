"""Mutant: the underdamped textbook formula used for every arm (0/0 at critical damping)."""
MUTATES = "arm_step_response"
import sympy

t = sympy.Symbol("t", nonnegative=True)


def arm_step_response(K, a):
    wn = sympy.sqrt(K)
    zeta = a / (2 * wn)
    wd = wn * sympy.sqrt(1 - zeta**2)
    return 1 - sympy.exp(-zeta * wn * t) * (sympy.cos(wd * t) + zeta * wn / wd * sympy.sin(wd * t))
