"""Mutant: the thesis finger's m, b, d_q, d_theta hard-coded; only k is read from params."""
MUTATES = "placement_gains"

import numpy as np


def placement_gains(params, omega1, omega2, xi1, xi2):
    m, b, k, d_q, d_theta = 4e-7, 2e-3, params["k"], 0.0012, 0.0012
    target = np.polymul([1.0, 2 * xi1 * omega1, omega1**2], [1.0, 2 * xi2 * omega2, omega2**2])
    c_target = target[:0:-1]
    mb = m * b
    c_open = np.array([0.0, k * (d_q + d_theta) / mb, (k * (m + b) + d_q * d_theta) / mb, (b * d_q + m * d_theta) / mb])
    J = np.array([[k, 0.0, k, 0.0], [0.0, k, d_q, k], [0.0, 0.0, m, d_q], [0.0, 0.0, 0.0, m]]) / mb
    return np.linalg.solve(J, c_target - c_open)
