"""Mutant: G = c I with the smallest admissible c, so the Schur complement is only semi-definite."""
MUTATES = "cascade_G"
import numpy as np


def cascade_G(Kd_imp, P):
    Kd, P = (np.atleast_2d(np.asarray(v, dtype=float)) for v in (Kd_imp, P))
    w, V = np.linalg.eigh(Kd)
    Kih = V @ np.diag(w ** -0.5) @ V.T
    c = np.linalg.eigvalsh(Kih @ P.T @ P @ Kih).max() / 4
    return c * np.eye(P.shape[0])
