"""Mutant: copies the printed typo of the notes, K/(s^2 (s + a) + K)."""
MUTATES = "arm_step_transform"

import sympy

t = sympy.Symbol("t", nonnegative=True)
s = sympy.Symbol("s")

def arm_step_transform(K, a):
    return K / (s**2 * (s + a) + K)
