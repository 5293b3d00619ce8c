"""Alternative: one stacked eigenvalue call for all stiffnesses (numpy broadcasting), returned as a list."""
ALTERNATIVE = "worst_real_parts"

import numpy as np


def worst_real_parts(params, K, k_values):
    ks = np.asarray(k_values, dtype=float)
    m, b, d_q, d_t = params["m"], params["b"], params["d_q"], params["d_theta"]
    K = np.asarray(K, dtype=float).ravel()
    A = np.zeros((ks.size, 4, 4))
    A[:, 0, 1] = A[:, 2, 3] = 1.0
    A[:, 1, 0], A[:, 1, 1], A[:, 1, 2] = -ks / m, -d_q / m, ks / m
    A[:, 3, 0], A[:, 3, 2], A[:, 3, 3] = ks / b, -ks / b, -d_t / b
    A[:, 3, :] -= K / b
    return np.linalg.eigvals(A).real.max(axis=1).tolist()
