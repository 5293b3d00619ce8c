"""Mutant: K = A/J but the damping is left as B (not divided by J)."""
MUTATES = "arm_constants"


def arm_constants(A, J, B):
    return A / J, B
