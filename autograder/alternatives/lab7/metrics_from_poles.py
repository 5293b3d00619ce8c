"""Alternative: omega_n and zeta read off the poles of s^2 + kd s + kp (np.roots), overshoot with numpy."""
ALTERNATIVE = "second_order_metrics"

import numpy as np


def second_order_metrics(kp, kd):
    p = np.roots([1.0, kd, kp])
    omega_n = float(np.sqrt(np.prod(p).real))
    zeta = float(-np.sum(p).real / (2 * omega_n))
    overshoot = float(100 * np.exp(-np.pi * zeta / np.sqrt(1 - zeta ** 2))) if zeta < 1 else 0.0
    return {"zeta": zeta, "omega_n": omega_n, "overshoot": overshoot}
