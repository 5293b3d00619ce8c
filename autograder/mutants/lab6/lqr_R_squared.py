"""Mutant: the input cost squared (R^2 where the cost is R u^2)."""
MUTATES = "lqr_gains"

import numpy as np
import scipy.linalg


def lqr_gains(params, Q, R):
    A, B = flexible_joint_matrices(params)
    R = np.atleast_2d(float(R) ** 2)
    S = scipy.linalg.solve_continuous_are(A, B, np.asarray(Q, dtype=float), R)
    return np.linalg.solve(R, B.T @ S).ravel()
