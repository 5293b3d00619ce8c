"""Mutant: the reflected load is scaled by eta instead of eta squared (missing square)."""
MUTATES = "reflected_damping"


def reflected_damping(B_motor, B_load, eta):
    return B_motor + eta * B_load
