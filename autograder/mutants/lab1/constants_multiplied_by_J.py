"""Mutant: multiplies by the inertia instead of dividing."""
MUTATES = "arm_constants"


def arm_constants(A, J, B):
    return A * J, B * J
