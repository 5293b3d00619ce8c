"""Mutant: the stiffness acts on q - q_des (pushes the joint away from the target)."""
MUTATES = "impedance_torque"
import numpy as np


def impedance_torque(q, q_dot, q_des, Kp_imp, Kd_imp):
    q, q_dot, q_des = (np.atleast_1d(np.asarray(v, dtype=float)) for v in (q, q_dot, q_des))
    Kp, Kd = np.atleast_2d(Kp_imp), np.atleast_2d(Kd_imp)
    return Kp @ (q - q_des) - Kd @ q_dot
