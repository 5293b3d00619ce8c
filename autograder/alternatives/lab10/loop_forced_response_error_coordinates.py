"""Alternative: python-control's initial_response in the coordinates (x, e), xhat = x - e afterwards."""
ALTERNATIVE = "simulate_observer_loop"

import control as ct
import numpy as np


def simulate_observer_loop(A, B, C, K, L, x0, xhat0, t):
    A = np.asarray(A, dtype=float)
    n = A.shape[0]
    BK = np.asarray(B, dtype=float).reshape(n, 1) @ np.asarray(K, dtype=float).reshape(1, n)
    LC = np.asarray(L, dtype=float).reshape(n, 1) @ np.asarray(C, dtype=float).reshape(1, n)
    M = np.block([[A - BK, BK], [np.zeros((n, n)), A - LC]])
    x0 = np.asarray(x0, dtype=float)
    sys = ct.ss(M, np.zeros((2 * n, 1)), np.eye(2 * n), np.zeros((2 * n, 1)))
    resp = ct.initial_response(sys, T=np.asarray(t, dtype=float), X0=np.concatenate([x0, x0 - np.asarray(xhat0, dtype=float)]))
    z = np.asarray(resp.outputs).T
    return z[:, :n], z[:, :n] - z[:, n:]
