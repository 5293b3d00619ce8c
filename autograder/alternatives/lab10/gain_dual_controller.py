"""Alternative: Ackermann's controller formula on the dual pair (A^T, C^T), L = (e_n^T Ctrb^-1 phi(A^T))^T."""
ALTERNATIVE = "observer_gain"

import numpy as np


def observer_gain(A, C, poles):
    At = np.asarray(A, dtype=float).T
    b = np.asarray(C, dtype=float).reshape(-1, 1)
    n = At.shape[0]
    ctrb = np.hstack([np.linalg.matrix_power(At, i) @ b for i in range(n)])
    phi = sum(a * np.linalg.matrix_power(At, n - i) for i, a in enumerate(np.real(np.poly(poles))))
    e_n = np.zeros(n)
    e_n[-1] = 1.0
    return (e_n @ np.linalg.solve(ctrb, phi)).ravel()
