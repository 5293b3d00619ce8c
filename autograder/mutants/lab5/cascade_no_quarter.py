"""Mutant: the factor 1/4 is dropped from the Schur complement."""
MUTATES = "cascade_condition"
import numpy as np


def cascade_condition(Kd_imp, P, G):
    Kd, P, G = (np.atleast_2d(np.asarray(v, dtype=float)) for v in (Kd_imp, P, G))
    S = Kd - P.T @ np.linalg.solve(G, P)
    margin = float(np.linalg.eigvalsh((S + S.T) / 2).min())
    return bool(margin > 0), margin
