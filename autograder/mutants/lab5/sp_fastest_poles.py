"""Mutant: the two fastest closed-loop poles are compared with the reduced model instead of the slowest."""
MUTATES = "singular_perturbation_holds"
import numpy as np


def singular_perturbation_holds(A_closed, M, Kp_imp, Kd_imp, D_q, tolerance):
    poles = np.linalg.eigvals(np.asarray(A_closed, dtype=float))
    fast = poles[np.argsort(np.abs(poles))][-2:]
    reduced = np.roots([M, Kd_imp + D_q, Kp_imp])
    error = max(np.min(np.abs(fast - p)) / abs(p) for p in reduced)
    return bool(error <= tolerance), float(error)
