"""Alternative: the rows built as a list of lists, each the previous one times A (no numpy arrays returned)."""
ALTERNATIVE = "observability_matrix"

import numpy as np


def observability_matrix(A, C):
    A = np.asarray(A, dtype=float)
    row = np.ravel(np.asarray(C, dtype=float))
    rows = []
    for _ in range(A.shape[0]):
        rows.append(row.tolist())
        row = row @ A
    return rows
