"""Alternative: the least-norm part by np.linalg.lstsq and the null direction from the SVD of P^T."""
ALTERNATIVE = "tendon_forces"

import numpy as np


def tendon_forces(tau, P, pretension):
    P = np.atleast_2d(np.asarray(P, dtype=float))
    tau = np.atleast_1d(np.asarray(tau, dtype=float))
    f_p = np.linalg.lstsq(P.T, tau, rcond=None)[0]
    h = np.linalg.svd(P.T)[2][-1]           # the right singular vector of the zero singular value
    h = h * np.sign(h.sum())
    h = h / h.min()
    alpha = max(pretension, *(-f_p / h))
    return list(f_p + alpha * h)
