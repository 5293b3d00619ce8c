"""Mutant: Kt Kb V / R, the electrical damping coefficient mixed into the stall torque."""
MUTATES = "stall_torque"


def stall_torque(V, R, Kt):
    return Kt * Kt * V / R
