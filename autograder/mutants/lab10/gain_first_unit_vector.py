"""Mutant: L = phi(A) O^-1 e_1, the first unit vector instead of the last."""
MUTATES = "observer_gain"

import numpy as np


def observer_gain(A, C, poles):
    A = np.asarray(A, dtype=float)
    n = A.shape[0]
    phi = sum(a * np.linalg.matrix_power(A, n - i) for i, a in enumerate(np.real(np.poly(poles))))
    e_1 = np.zeros(n)
    e_1[0] = 1.0
    return phi @ np.linalg.solve(observability_matrix(A, C), e_1)
