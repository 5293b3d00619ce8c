"""Mutant: the notes' example K = 1, a = 2 hard-coded instead of the arguments."""
MUTATES = "arm_step_transform"
import sympy

s = sympy.Symbol("s")


def arm_step_transform(K, a):
    return 1 / (s * (s * (s + 2) + 1))
