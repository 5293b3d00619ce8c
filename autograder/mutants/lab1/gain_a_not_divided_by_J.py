"""Mutant: a = B is used instead of a = B/J (the example's J = 1 hides it), then A = K J."""
MUTATES = "gain_for_overshoot"
import math


def gain_for_overshoot(J, B, overshoot):
    L = math.log(overshoot / 100.0)
    zeta = -L / math.sqrt(math.pi**2 + L**2)
    return (B / (2.0 * zeta)) ** 2 * J
