"""Mutant: singular values below 0.01 counted as zero (an absolute tolerance far too loose)."""
MUTATES = "observability_rank"

import numpy as np


def observability_rank(A, C):
    O = observability_matrix(A, C)
    return int(np.linalg.matrix_rank(O, tol=1e-2))
