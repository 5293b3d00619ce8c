"""Mutant: 1/eta for eta, the load inertia grows by 1/eta^2 instead of shrinking by eta^2."""
MUTATES = "reflected_inertia"


def reflected_inertia(J_motor, J_load, eta):
    return J_motor + J_load / eta**2
