"""Mutant: G = I without scaling it to Kd_imp and P."""
MUTATES = "cascade_G"
import numpy as np


def cascade_G(Kd_imp, P):
    P = np.atleast_2d(np.asarray(P, dtype=float))
    return np.eye(P.shape[0])
