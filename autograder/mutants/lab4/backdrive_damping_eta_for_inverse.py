"""Mutant: eta for 1/eta, the rotor damping shrinks by eta^2 instead of growing by 1/eta^2."""
MUTATES = "backdrive_damping"


def backdrive_damping(B_motor, B_load, eta):
    return B_load + eta**2 * B_motor
