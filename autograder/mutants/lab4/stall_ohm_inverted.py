"""Mutant: Ohm's law turned upside down, I = V R."""
MUTATES = "stall_torque"


def stall_torque(V, R, Kt):
    return Kt * V * R
