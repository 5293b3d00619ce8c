"""Alternative: np.einsum for the matrix products, a list of floats returned."""
ALTERNATIVE = "impedance_torque"

import numpy as np


def impedance_torque(q, q_dot, q_des, Kp_imp, Kd_imp):
    n = np.size(q)
    Kp = np.asarray(Kp_imp, dtype=float).reshape(n, n)
    Kd = np.asarray(Kd_imp, dtype=float).reshape(n, n)
    e = np.reshape(q_des, n) - np.reshape(q, n)
    return [float(v) for v in np.einsum("ij,j->i", Kp, e) - np.einsum("ij,j->i", Kd, np.reshape(q_dot, n))]
