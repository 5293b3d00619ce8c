"""Mutant: gains read as numbers (float(K)), so the n x n matrices of several joints raise."""
MUTATES = "impedance_torque"

import numpy as np


def impedance_torque(q, q_dot, q_des, Kp_imp, Kd_imp):
    q, q_dot, q_des = (np.atleast_1d(np.asarray(v, dtype=float)) for v in (q, q_dot, q_des))
    return float(np.squeeze(Kp_imp)) * (q_des - q) - float(np.squeeze(Kd_imp)) * q_dot
