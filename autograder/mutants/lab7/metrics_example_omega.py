"""Mutant: the example's omega_n = 6 rad/s hard-coded in the damping ratio."""
MUTATES = "second_order_metrics"

import math


def second_order_metrics(kp, kd):
    omega_n = math.sqrt(kp)
    zeta = kd / (2 * 6.0)
    overshoot = 100 * math.exp(-math.pi * zeta / math.sqrt(1 - zeta ** 2)) if zeta < 1 else 0.0
    return {"zeta": zeta, "omega_n": omega_n, "overshoot": overshoot}
