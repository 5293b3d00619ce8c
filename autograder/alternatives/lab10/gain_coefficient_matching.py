"""Alternative: L by matching the coefficients of det(sI - A + L C), affine in L, found column by column."""
ALTERNATIVE = "observer_gain"

import numpy as np


def observer_gain(A, C, poles):
    A = np.asarray(A, dtype=float)
    C = np.asarray(C, dtype=float).reshape(1, -1)
    n = A.shape[0]
    open_loop = np.poly(A)[1:]
    J = np.column_stack([np.poly(A - np.outer(np.eye(n)[i], C))[1:] - open_loop for i in range(n)])
    return np.linalg.solve(J, np.real(np.poly(poles))[1:] - open_loop)
