"""Mutant: floor division // (integer-division habit) instead of true division."""
MUTATES = "arm_constants"


def arm_constants(A, J, B):
    return A // J, B // J
