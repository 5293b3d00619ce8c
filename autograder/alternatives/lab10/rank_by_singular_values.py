"""Alternative: the rank counted from the singular values of O, relative tolerance 1e-10."""
ALTERNATIVE = "observability_rank"

import numpy as np


def observability_rank(A, C):
    s = np.linalg.svd(np.asarray(observability_matrix(A, C), dtype=float), compute_uv=False)
    return int(np.sum(s > 1e-10 * s.max()))
