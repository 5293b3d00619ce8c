"""Mutant: forward Euler on the given time grid, too coarse for the joint's fast modes."""
MUTATES = "setpoint_response"

import numpy as np


def setpoint_response(params, K, q_des, t):
    A, B = flexible_joint_matrices(params)
    K = np.asarray(K, dtype=float).reshape(4)
    x_des = np.array([q_des, 0.0, q_des, 0.0])
    A_cl = A - B @ K[None, :]
    t = np.asarray(t, dtype=float)
    e = np.zeros((t.size, 4))
    e[0] = -x_des
    for i in range(1, t.size):
        e[i] = e[i - 1] + (t[i] - t[i - 1]) * (A_cl @ e[i - 1])
    return e + x_des, -e @ K
