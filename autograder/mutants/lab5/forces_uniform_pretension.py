"""Mutant: the same pretension is added to every tendon, which is not in the null space of P^T in general."""
MUTATES = "tendon_forces"
import numpy as np


def tendon_forces(tau, P, pretension):
    P = np.atleast_2d(np.asarray(P, dtype=float))
    tau = np.atleast_1d(np.asarray(tau, dtype=float))
    f_p = np.linalg.pinv(P.T) @ tau
    alpha = max(float(pretension), float(np.max(-f_p)))
    return f_p + alpha * np.ones(P.shape[0])
