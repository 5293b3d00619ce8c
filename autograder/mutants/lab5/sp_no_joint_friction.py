"""Mutant: the reduced model leaves out the joint friction D_q."""
MUTATES = "singular_perturbation_holds"
import numpy as np


def singular_perturbation_holds(A_closed, fast_poles, M, Kp_imp, Kd_imp, D_q, spectral_radius,
                                min_ratio=5.0, max_error=0.2):
    poles = np.linalg.eigvals(np.asarray(A_closed, dtype=float))
    slow = poles[np.argsort(np.abs(poles))][:2]
    reduced = np.roots([M, Kd_imp, Kp_imp])
    error = float(max(np.min(np.abs(slow - p)) / abs(p) for p in reduced))
    ratio = float(np.min(np.abs(fast_poles)) / np.max(np.abs(reduced)))
    holds = ratio >= min_ratio and error <= max_error and spectral_radius < 1.0
    return bool(holds), error, ratio
