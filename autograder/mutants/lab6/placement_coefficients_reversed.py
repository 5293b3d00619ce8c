"""Mutant: np.polymul's coefficients (highest power first) matched against [c0, c1, c2, c3] unreversed."""
MUTATES = "placement_gains"

import numpy as np


def placement_gains(params, omega1, omega2, xi1, xi2):
    m, b, k, d_q, d_theta = (params[key] for key in ("m", "b", "k", "d_q", "d_theta"))
    target = np.polymul([1.0, 2 * xi1 * omega1, omega1**2], [1.0, 2 * xi2 * omega2, omega2**2])
    c_target = target[1:]
    mb = m * b
    c_open = np.array([0.0, k * (d_q + d_theta) / mb, (k * (m + b) + d_q * d_theta) / mb, (b * d_q + m * d_theta) / mb])
    J = np.array([[k, 0.0, k, 0.0], [0.0, k, d_q, k], [0.0, 0.0, m, d_q], [0.0, 0.0, 0.0, m]]) / mb
    return np.linalg.solve(J, c_target - c_open)
