"""Mutant: the rotor inertia is divided by eta instead of eta squared (missing square)."""
MUTATES = "backdrive_inertia"


def backdrive_inertia(J_motor, J_load, eta):
    return J_load + J_motor / eta
