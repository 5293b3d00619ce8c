"""Linear-system helpers shared by the joint models: gain rows, closed loop ``A - B K``, LQR, Riccati, propagation.
"""
from __future__ import annotations

import control as ct
import numpy as np
import scipy.linalg

#: Private helpers only: nothing here is part of the models' API.
__all__: list[str] = []


def _as_gain_row(K, n):
    K = np.asarray(K, dtype=float).reshape(-1)
    if K.shape != (n,):
        raise ValueError(f"expected {n} state-feedback gains, got an array of shape {np.shape(K)}")
    return K


def _propagate(A, x0, t):
    """Exact solution of x' = A x at the times t (matrix exponential; one expm per distinct step)."""
    t = np.asarray(t, dtype=float).reshape(-1)
    out = np.empty((t.size, x0.size))
    out[0] = scipy.linalg.expm(A * t[0]) @ x0
    steps = np.diff(t)
    uniform = steps.size and np.allclose(steps, steps[0], rtol=1e-9, atol=0.0)
    phi = scipy.linalg.expm(A * steps[0]) if uniform else None
    for i in range(1, t.size):
        out[i] = phi @ out[i - 1] if uniform else scipy.linalg.expm(A * t[i]) @ x0
    return out


def _closed_loop_matrix(A, B, K):
    # Shared by both plants: A - B K for a gain row of the plant's order (u = -K x).
    return A - B @ _as_gain_row(K, A.shape[0])[None, :]


def _lqr_row(A, B, Q, R):
    K, _, _ = ct.lqr(A, B, np.asarray(Q, dtype=float), np.atleast_2d(float(np.squeeze(R))))
    return np.asarray(K, dtype=float).reshape(-1)


def _riccati(A, B, Q, R):
    return scipy.linalg.solve_continuous_are(A, B, np.asarray(Q, dtype=float), np.atleast_2d(float(np.squeeze(R))))
