"""Mutant: the ratio is applied to the motor's inertia instead of the load's."""
MUTATES = "reflected_inertia"


def reflected_inertia(J_motor, J_load, eta):
    return eta**2 * J_motor + J_load
