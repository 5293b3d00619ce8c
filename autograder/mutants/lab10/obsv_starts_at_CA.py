"""Mutant: rows C A^1 ... C A^n, the first row C forgotten."""
MUTATES = "observability_matrix"

import numpy as np


def observability_matrix(A, C):
    A = np.asarray(A, dtype=float)
    C = np.asarray(C, dtype=float).reshape(1, -1)
    return np.vstack([C @ np.linalg.matrix_power(A, i + 1) for i in range(A.shape[0])])
