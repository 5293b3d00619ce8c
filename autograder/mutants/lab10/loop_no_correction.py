"""Mutant: the observer runs the model alone, the correction L (y - C xhat) left out."""
MUTATES = "simulate_observer_loop"

import numpy as np
import scipy.linalg


def simulate_observer_loop(A, B, C, K, L, x0, xhat0, t):
    A = np.asarray(A, dtype=float)
    n = A.shape[0]
    B = np.asarray(B, dtype=float).reshape(n, 1)
    K = np.asarray(K, dtype=float).reshape(1, n)
    M = np.block([[A, -B @ K], [np.zeros((n, n)), A - B @ K]])
    z0 = np.concatenate([np.asarray(x0, dtype=float), np.asarray(xhat0, dtype=float)])
    z = np.array([scipy.linalg.expm(M * ti) @ z0 for ti in np.asarray(t, dtype=float)])
    return z[:, :n], z[:, n:]
