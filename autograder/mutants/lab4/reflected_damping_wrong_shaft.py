"""Mutant: the ratio is applied to the motor's damping instead of the load's."""
MUTATES = "reflected_damping"


def reflected_damping(B_motor, B_load, eta):
    return eta**2 * B_motor + B_load
