"""Mutant: the damping term is added with the wrong sign (+Kd q_dot pumps energy in)."""
MUTATES = "impedance_torque"
import numpy as np


def impedance_torque(q, q_dot, q_des, Kp_imp, Kd_imp):
    q, q_dot, q_des = (np.atleast_1d(np.asarray(v, dtype=float)) for v in (q, q_dot, q_des))
    Kp, Kd = np.atleast_2d(Kp_imp), np.atleast_2d(Kd_imp)
    return Kp @ (q_des - q) + Kd @ q_dot
