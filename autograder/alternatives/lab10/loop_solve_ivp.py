"""Alternative: plant and observer integrated by scipy's solve_ivp (RK45, tight tolerances) instead of expm."""
ALTERNATIVE = "simulate_observer_loop"

import numpy as np
import scipy.integrate


def simulate_observer_loop(A, B, C, K, L, x0, xhat0, t):
    A = np.asarray(A, dtype=float)
    n = A.shape[0]
    b = np.asarray(B, dtype=float).reshape(n)
    c = np.asarray(C, dtype=float).reshape(n)
    K = np.asarray(K, dtype=float).reshape(n)
    L = np.asarray(L, dtype=float).reshape(n)

    def rhs(_, z):
        x, xhat = z[:n], z[n:]
        u = -K @ xhat
        return np.concatenate([A @ x + b * u, A @ xhat + b * u + L * (c @ x - c @ xhat)])

    t = np.asarray(t, dtype=float)
    sol = scipy.integrate.solve_ivp(rhs, (t[0], t[-1]), np.concatenate([x0, xhat0]), t_eval=t, rtol=1e-8, atol=1e-10)
    return sol.y[:n].T, sol.y[n:].T
