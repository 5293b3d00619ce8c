"""Mutant: the reflected (motor-side) value B_M + eta^2 B_L is returned instead of the load-side one."""
MUTATES = "backdrive_damping"


def backdrive_damping(B_motor, B_load, eta):
    return B_motor + eta**2 * B_load
