"""Mutant: returns the stall current V / R, forgetting to multiply by the torque constant."""
MUTATES = "stall_torque"


def stall_torque(V, R, Kt):
    return V / R
