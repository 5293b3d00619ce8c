"""Mutant: log10 instead of the natural log when inverting the overshoot formula."""
MUTATES = "gain_for_overshoot"
import math


def gain_for_overshoot(J, B, overshoot):
    L = math.log10(overshoot / 100.0)
    zeta = -L / math.sqrt(math.pi**2 + L**2)
    return (B / J / (2.0 * zeta)) ** 2 * J
