"""Alternative: a larger but valid G = trace(P^T P) / lambda_min(Kd) I (the trace bounds the largest eigenvalue)."""
ALTERNATIVE = "cascade_G"

import numpy as np


def cascade_G(Kd_imp, P):
    Kd = np.atleast_2d(np.asarray(Kd_imp, dtype=float))
    P = np.atleast_2d(np.asarray(P, dtype=float))
    return np.trace(P.T @ P) / np.linalg.eigvalsh(Kd).min() * np.eye(P.shape[0])
