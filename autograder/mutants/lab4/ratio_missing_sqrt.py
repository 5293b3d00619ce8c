"""Mutant: inertia matching written as J_M = eta J_L (the square is missing), eta = J_M / J_L."""
MUTATES = "best_gear_ratio"


def best_gear_ratio(J_motor, J_load):
    return J_motor / J_load
