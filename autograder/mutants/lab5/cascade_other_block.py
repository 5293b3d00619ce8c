"""Mutant: eliminates the Kd block instead (G - P Kd^-1 P^T / 4): right verdict, wrong margin."""
MUTATES = "cascade_condition"
import numpy as np


def cascade_condition(Kd_imp, P, G):
    Kd, P, G = (np.atleast_2d(np.asarray(v, dtype=float)) for v in (Kd_imp, P, G))
    S = G - 0.25 * P @ np.linalg.solve(Kd, P.T)
    margin = float(np.linalg.eigvalsh((S + S.T) / 2).min())
    return bool(margin > 0), margin
