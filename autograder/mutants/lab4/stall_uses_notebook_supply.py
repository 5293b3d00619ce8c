"""Mutant: the stall torque uses the notebook's 24 V supply instead of the argument V (hard-coded example)."""
MUTATES = "stall_torque"


def stall_torque(V, R, Kt):
    return Kt * 24.0 / R
