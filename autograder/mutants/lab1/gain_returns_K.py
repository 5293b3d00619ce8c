"""Mutant: returns K = A/J instead of the amplifier gain A."""
MUTATES = "gain_for_overshoot"
import math


def gain_for_overshoot(J, B, overshoot):
    L = math.log(overshoot / 100.0)
    zeta = -L / math.sqrt(math.pi**2 + L**2)
    return (B / J / (2.0 * zeta)) ** 2
