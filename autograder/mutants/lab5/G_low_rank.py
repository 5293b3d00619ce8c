"""Mutant: G = P Kd^-1 P^T / 4, which is singular when there are more tendons than joints."""
MUTATES = "cascade_G"
import numpy as np


def cascade_G(Kd_imp, P):
    Kd, P = (np.atleast_2d(np.asarray(v, dtype=float)) for v in (Kd_imp, P))
    return 0.25 * P @ np.linalg.solve(Kd, P.T)
