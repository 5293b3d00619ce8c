"""Mutant: the reduced model leaves out the joint friction D_q."""
MUTATES = "singular_perturbation_holds"
import numpy as np


def singular_perturbation_holds(A_closed, M, Kp_imp, Kd_imp, D_q, tolerance):
    poles = np.linalg.eigvals(np.asarray(A_closed, dtype=float))
    slow = poles[np.argsort(np.abs(poles))][:2]
    reduced = np.roots([M, Kd_imp, Kp_imp])
    error = max(np.min(np.abs(slow - p)) / abs(p) for p in reduced)
    return bool(error <= tolerance), float(error)
