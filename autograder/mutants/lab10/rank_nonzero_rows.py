"""Mutant: the number of non-zero rows of the observability matrix taken for its rank."""
MUTATES = "observability_rank"

import numpy as np


def observability_rank(A, C):
    O = np.asarray(observability_matrix(A, C), dtype=float)
    return int(np.sum(np.abs(O).max(axis=1) > 0))
