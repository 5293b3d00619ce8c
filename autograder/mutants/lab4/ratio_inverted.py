"""Mutant: eta for 1/eta, returns the reduction n = sqrt(J_L / J_M) instead of eta."""
MUTATES = "best_gear_ratio"

import math


def best_gear_ratio(J_motor, J_load):
    return math.sqrt(J_load / J_motor)
