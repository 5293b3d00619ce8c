"""Mutant: rows C (A^T)^i, the matrix of the dual pair built with A transposed."""
MUTATES = "observability_matrix"

import numpy as np


def observability_matrix(A, C):
    A = np.asarray(A, dtype=float)
    C = np.asarray(C, dtype=float).reshape(1, -1)
    return np.vstack([C @ np.linalg.matrix_power(A.T, i) for i in range(A.shape[0])])
