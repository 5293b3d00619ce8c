"""Mutant: the rank of [C^T, A C^T, ...] (controllability of (A, C^T)) instead of observability."""
MUTATES = "observability_rank"

import numpy as np


def observability_rank(A, C):
    A = np.asarray(A, dtype=float)
    c = np.asarray(C, dtype=float).reshape(-1, 1)
    cols = [np.linalg.matrix_power(A, i) @ c for i in range(A.shape[0])]
    return int(np.linalg.matrix_rank(np.hstack(cols)))
