"""Mutant: the rotor damping is divided by eta instead of eta squared (missing square)."""
MUTATES = "backdrive_damping"


def backdrive_damping(B_motor, B_load, eta):
    return B_load + B_motor / eta
