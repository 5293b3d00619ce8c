"""Mutant: the reflected load is scaled by eta instead of eta squared (missing square)."""
MUTATES = "reflected_inertia"


def reflected_inertia(J_motor, J_load, eta):
    return J_motor + eta * J_load
