"""Mutant: the overshoot is given as a fraction of the step, not in percent."""
MUTATES = "second_order_metrics"

import math


def second_order_metrics(kp, kd):
    omega_n = math.sqrt(kp)
    zeta = kd / (2 * omega_n)
    overshoot = math.exp(-math.pi * zeta / math.sqrt(1 - zeta ** 2)) if zeta < 1 else 0.0
    return {"zeta": zeta, "omega_n": omega_n, "overshoot": overshoot}
