"""Mutant: Ackermann's controller formula on (A, C^T) without the transposition of A (no duality)."""
MUTATES = "observer_gain"

import numpy as np


def observer_gain(A, C, poles):
    A = np.asarray(A, dtype=float)
    n = A.shape[0]
    c = np.asarray(C, dtype=float).reshape(-1, 1)
    ctrb = np.hstack([np.linalg.matrix_power(A, i) @ c for i in range(n)])
    phi = sum(a * np.linalg.matrix_power(A, n - i) for i, a in enumerate(np.real(np.poly(poles))))
    e_n = np.zeros(n)
    e_n[-1] = 1.0
    return e_n @ np.linalg.solve(ctrb, phi)
