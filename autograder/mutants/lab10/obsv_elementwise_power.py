"""Mutant: rows C A**i with an entry-wise power instead of the matrix power."""
MUTATES = "observability_matrix"

import numpy as np


def observability_matrix(A, C):
    A = np.asarray(A, dtype=float)
    C = np.asarray(C, dtype=float).reshape(1, -1)
    return np.vstack([C @ (A ** i) for i in range(A.shape[0])])
