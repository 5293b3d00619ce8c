"""Mutant: scales G with the smallest eigenvalue of P^T P instead of the largest."""
MUTATES = "cascade_G"
import numpy as np


def cascade_G(Kd_imp, P):
    Kd, P = (np.atleast_2d(np.asarray(v, dtype=float)) for v in (Kd_imp, P))
    c = np.linalg.eigvalsh(P.T @ P).min() / (4 * np.linalg.eigvalsh(Kd).min())
    return 2.0 * c * np.eye(P.shape[0])
