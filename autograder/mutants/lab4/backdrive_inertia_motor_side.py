"""Mutant: the reflected (motor-side) value J_M + eta^2 J_L is returned instead of the load-side one."""
MUTATES = "backdrive_inertia"


def backdrive_inertia(J_motor, J_load, eta):
    return J_motor + eta**2 * J_load
