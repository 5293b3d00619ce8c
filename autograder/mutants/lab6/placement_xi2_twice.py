"""Mutant: the coefficient of s uses xi2 for both oscillators (as printed in the thesis's eq. 12.14)."""
MUTATES = "placement_gains"

import numpy as np


def placement_gains(params, omega1, omega2, xi1, xi2):
    m, b, k, d_q, d_theta = (params[key] for key in ("m", "b", "k", "d_q", "d_theta"))
    c_target = np.array([omega1**2 * omega2**2,
                         2 * (xi2 * omega1**2 * omega2 + xi2 * omega1 * omega2**2),
                         omega1**2 + omega2**2 + 4 * xi1 * xi2 * omega1 * omega2,
                         2 * (xi1 * omega1 + xi2 * omega2)])
    mb = m * b
    c_open = np.array([0.0, k * (d_q + d_theta) / mb, (k * (m + b) + d_q * d_theta) / mb, (b * d_q + m * d_theta) / mb])
    J = np.array([[k, 0.0, k, 0.0], [0.0, k, d_q, k], [0.0, 0.0, m, d_q], [0.0, 0.0, 0.0, m]]) / mb
    return np.linalg.solve(J, c_target - c_open)
