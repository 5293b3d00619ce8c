"""Mutant: only the diagonals of the gain matrices are used (right for one joint, wrong for coupled damping)."""
MUTATES = "impedance_torque"

import numpy as np


def impedance_torque(q, q_dot, q_des, Kp_imp, Kd_imp):
    q, q_dot, q_des = (np.atleast_1d(np.asarray(v, dtype=float)) for v in (q, q_dot, q_des))
    kp = np.diag(np.atleast_2d(np.asarray(Kp_imp, dtype=float)))
    kd = np.diag(np.atleast_2d(np.asarray(Kd_imp, dtype=float)))
    return kp * (q_des - q) - kd * q_dot
