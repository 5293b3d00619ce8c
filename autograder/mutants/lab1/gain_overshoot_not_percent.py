"""Mutant: takes the log of the overshoot in percent, ln(Mp) instead of ln(Mp/100)."""
MUTATES = "gain_for_overshoot"
import math


def gain_for_overshoot(J, B, overshoot):
    L = math.log(overshoot)
    zeta = abs(L) / math.sqrt(math.pi**2 + L**2)
    return (B / J / (2.0 * zeta)) ** 2 * J
