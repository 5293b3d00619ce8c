"""Mutant: K and a returned in the wrong order."""
MUTATES = "arm_constants"


def arm_constants(A, J, B):
    return B / J, A / J
