"""Mutant: the pretension is never raised, so a large torque leaves a tendon pushing."""
MUTATES = "tendon_forces"
import numpy as np
import scipy.linalg


def tendon_forces(tau, P, pretension):
    P = np.atleast_2d(np.asarray(P, dtype=float))
    tau = np.atleast_1d(np.asarray(tau, dtype=float))
    f_p = np.linalg.pinv(P.T) @ tau
    h = scipy.linalg.null_space(P.T)[:, 0]
    h = h * np.sign(h.sum())
    h = h / h.min()
    return f_p + float(pretension) * h
