"""Mutant: zeta = -ln(Mp/100) / pi, the small-damping shortcut applied everywhere."""
MUTATES = "gain_for_overshoot"
import math


def gain_for_overshoot(J, B, overshoot):
    zeta = -math.log(overshoot / 100.0) / math.pi
    return (B / J / (2.0 * zeta)) ** 2 * J
