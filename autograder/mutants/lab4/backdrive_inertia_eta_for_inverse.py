"""Mutant: eta for 1/eta, the rotor inertia shrinks by eta^2 instead of growing by 1/eta^2."""
MUTATES = "backdrive_inertia"


def backdrive_inertia(J_motor, J_load, eta):
    return J_load + eta**2 * J_motor
