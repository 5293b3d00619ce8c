"""Mutant: tests W with -G in the lower block, exactly as eq. 11.21 prints it."""
MUTATES = "cascade_condition"
import numpy as np


def cascade_condition(Kd_imp, P, G):
    Kd, P, G = (np.atleast_2d(np.asarray(v, dtype=float)) for v in (Kd_imp, P, G))
    W = np.block([[Kd, P.T / 2], [P / 2, -G]])
    margin = float(np.linalg.eigvalsh(W).min())
    return bool(margin > 0), margin
