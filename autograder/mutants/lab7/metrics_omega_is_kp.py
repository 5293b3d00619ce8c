"""Mutant: the natural frequency taken as kp itself (kp is omega_n squared)."""
MUTATES = "second_order_metrics"

import math


def second_order_metrics(kp, kd):
    omega_n = kp
    zeta = kd / (2 * math.sqrt(kp))
    overshoot = 100 * math.exp(-math.pi * zeta / math.sqrt(1 - zeta ** 2)) if zeta < 1 else 0.0
    return {"zeta": zeta, "omega_n": omega_n, "overshoot": overshoot}
