"""Mutant: returns the closed loop K/(s^2 + a s + K) without the 1/s of the step."""
MUTATES = "arm_step_transform"

import sympy

t = sympy.Symbol("t", nonnegative=True)
s = sympy.Symbol("s")

def arm_step_transform(K, a):
    return K / (s * (s + a) + K)
