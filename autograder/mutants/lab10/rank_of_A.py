"""Mutant: the rank of A instead of the rank of the observability matrix."""
MUTATES = "observability_rank"

import numpy as np


def observability_rank(A, C):
    return int(np.linalg.matrix_rank(np.asarray(A, dtype=float)))
