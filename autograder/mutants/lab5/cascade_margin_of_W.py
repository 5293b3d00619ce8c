"""Mutant: the margin is the smallest eigenvalue of W itself, not of its Schur complement (same verdict)."""
MUTATES = "cascade_condition"

import numpy as np


def cascade_condition(Kd_imp, P, G):
    Kd = np.atleast_2d(np.asarray(Kd_imp, dtype=float))
    P = np.atleast_2d(np.asarray(P, dtype=float))
    G = np.atleast_2d(np.asarray(G, dtype=float))
    W = np.block([[Kd, P.T / 2], [P / 2, G]])
    margin = float(np.linalg.eigvalsh(W).min())
    return bool(margin > 0), margin
