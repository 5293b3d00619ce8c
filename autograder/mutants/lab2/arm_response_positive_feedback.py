"""Mutant: inverts the step response of the positive-feedback loop."""
MUTATES = "arm_step_response"

import sympy

t = sympy.Symbol("t", nonnegative=True)
s = sympy.Symbol("s")

def arm_step_response(K, a):
    return sympy.inverse_laplace_transform(K / (s * (s * (s + a) - K)), s, t)
