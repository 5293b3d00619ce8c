"""Mutant: the speed is returned in rpm instead of rad/s."""
MUTATES = "no_load_speed"

import math


def no_load_speed(V, R, Kt, B):
    return Kt * V / (R * B + Kt * Kt) * 60.0 / (2.0 * math.pi)
