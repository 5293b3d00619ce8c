"""Mutant: the controller feeds back the true state, u = -K x, as if it were measured."""
MUTATES = "simulate_observer_loop"

import numpy as np
import scipy.linalg


def simulate_observer_loop(A, B, C, K, L, x0, xhat0, t):
    A = np.asarray(A, dtype=float)
    n = A.shape[0]
    B = np.asarray(B, dtype=float).reshape(n, 1)
    C = np.asarray(C, dtype=float).reshape(1, n)
    K = np.asarray(K, dtype=float).reshape(1, n)
    L = np.asarray(L, dtype=float).reshape(n, 1)
    M = np.block([[A - B @ K, np.zeros((n, n))], [L @ C - B @ K, A - L @ C]])
    z0 = np.concatenate([np.asarray(x0, dtype=float), np.asarray(xhat0, dtype=float)])
    z = np.array([scipy.linalg.expm(M * ti) @ z0 for ti in np.asarray(t, dtype=float)])
    return z[:, :n], z[:, n:]
