"""Mutant: the wanted polynomial built from the negated poles (roots in the right half-plane)."""
MUTATES = "observer_gain"

import numpy as np


def observer_gain(A, C, poles):
    A = np.asarray(A, dtype=float)
    n = A.shape[0]
    coeffs = np.real(np.poly(-np.asarray(poles, dtype=complex)))
    phi = sum(a * np.linalg.matrix_power(A, n - i) for i, a in enumerate(coeffs))
    e_n = np.zeros(n)
    e_n[-1] = 1.0
    return phi @ np.linalg.solve(observability_matrix(A, C), e_n)
