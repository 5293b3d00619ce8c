"""Mutant: G sized with the largest eigenvalue of Kd_imp instead of the smallest."""
MUTATES = "cascade_G"

import numpy as np


def cascade_G(Kd_imp, P):
    Kd = np.atleast_2d(np.asarray(Kd_imp, dtype=float))
    P = np.atleast_2d(np.asarray(P, dtype=float))
    c = np.linalg.eigvalsh(P.T @ P).max() / (4 * np.linalg.eigvalsh(Kd).max())
    return 2.0 * c * np.eye(P.shape[0])
