"""Mutant: closes the loop with positive feedback, K/(s (s^2 + a s - K))."""
MUTATES = "arm_step_transform"

import sympy

t = sympy.Symbol("t", nonnegative=True)
s = sympy.Symbol("s")

def arm_step_transform(K, a):
    return K / (s * (s * (s + a) - K))
