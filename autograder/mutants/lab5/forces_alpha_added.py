"""Mutant: the extra pretension is added to the requested one instead of replacing it (alpha too large)."""
MUTATES = "tendon_forces"

import numpy as np
import scipy.linalg


def tendon_forces(tau, P, pretension):
    P = np.atleast_2d(np.asarray(P, dtype=float))
    f_p = np.linalg.pinv(P.T) @ np.atleast_1d(np.asarray(tau, dtype=float))
    h = scipy.linalg.null_space(P.T)[:, 0]
    h = h * np.sign(h.sum())
    h = h / h.min()
    return f_p + (float(pretension) + max(0.0, float(np.max(-f_p / h)))) * h
