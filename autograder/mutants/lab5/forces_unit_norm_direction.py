"""Mutant: the null-space direction keeps unit length instead of being scaled to min(h) = 1."""
MUTATES = "tendon_forces"
import numpy as np
import scipy.linalg


def tendon_forces(tau, P, pretension):
    P = np.atleast_2d(np.asarray(P, dtype=float))
    tau = np.atleast_1d(np.asarray(tau, dtype=float))
    f_p = np.linalg.pinv(P.T) @ tau
    h = scipy.linalg.null_space(P.T)[:, 0]
    h = h * np.sign(h.sum())
    alpha = max(float(pretension), float(np.max(-f_p / h)))
    return f_p + alpha * h
