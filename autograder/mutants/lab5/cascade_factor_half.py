"""Mutant: the Schur complement uses 1/2 instead of 1/4 (the off-diagonal blocks counted once)."""
MUTATES = "cascade_condition"
import numpy as np


def cascade_condition(Kd_imp, P, G):
    Kd, P, G = (np.atleast_2d(np.asarray(v, dtype=float)) for v in (Kd_imp, P, G))
    S = Kd - 0.5 * P.T @ np.linalg.solve(G, P)
    margin = float(np.linalg.eigvalsh((S + S.T) / 2).min())
    return bool(margin > 0), margin
