"""Mutant: 1/eta for eta, the load damping grows by 1/eta^2 instead of shrinking by eta^2."""
MUTATES = "reflected_damping"


def reflected_damping(B_motor, B_load, eta):
    return B_motor + B_load / eta**2
