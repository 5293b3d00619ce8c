"""Mutant: phi(A) with the polynomial's coefficients taken in the wrong order (a0 A^n + ... + 1)."""
MUTATES = "observer_gain"

import numpy as np


def observer_gain(A, C, poles):
    A = np.asarray(A, dtype=float)
    n = A.shape[0]
    coeffs = np.real(np.poly(poles))[::-1]
    phi = sum(a * np.linalg.matrix_power(A, n - i) for i, a in enumerate(coeffs))
    e_n = np.zeros(n)
    e_n[-1] = 1.0
    return phi @ np.linalg.solve(observability_matrix(A, C), e_n)
