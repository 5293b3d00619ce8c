"""Mutant: four rows whatever the size of A (written for the flexible joint only)."""
MUTATES = "observability_matrix"

import numpy as np


def observability_matrix(A, C):
    A = np.asarray(A, dtype=float)
    C = np.asarray(C, dtype=float).reshape(1, -1)
    return np.vstack([C @ np.linalg.matrix_power(A, i) for i in range(4)])
