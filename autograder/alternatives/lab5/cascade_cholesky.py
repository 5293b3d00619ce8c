"""Alternative: the verdict from a Cholesky factorisation of W, the margin from scipy's symmetric eigensolver."""
ALTERNATIVE = "cascade_condition"

import numpy as np
import scipy.linalg


def cascade_condition(Kd_imp, P, G):
    Kd, P, G = (np.atleast_2d(np.asarray(v, dtype=float)) for v in (Kd_imp, P, G))
    S = Kd - P.T @ scipy.linalg.solve(G, P, assume_a="pos") / 4
    try:
        np.linalg.cholesky(np.block([[Kd, P.T / 2], [P / 2, G]]))
        holds = True
    except np.linalg.LinAlgError:
        holds = False
    return holds, scipy.linalg.eigh(S, eigvals_only=True)[0]
