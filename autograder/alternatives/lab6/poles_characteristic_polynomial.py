"""Alternative: the poles as the roots of det(sI - A + B K) (np.poly then np.roots), A and B built with np.block."""
ALTERNATIVE = ("flexible_joint_matrices", "closed_loop_poles")

import numpy as np


def flexible_joint_matrices(params):
    m, b, k, d_q, d_theta = params["m"], params["b"], params["k"], params["d_q"], params["d_theta"]
    link = np.array([[0.0, 1.0], [-k / m, -d_q / m]])
    motor = np.array([[0.0, 1.0], [-k / b, -d_theta / b]])
    A = np.block([[link, np.array([[0.0, 0.0], [k / m, 0.0]])], [np.array([[0.0, 0.0], [k / b, 0.0]]), motor]])
    return A, np.vstack([np.zeros((3, 1)), [[1.0 / b]]])


def closed_loop_poles(params, K):
    A, B = (np.array(M) for M in flexible_joint_matrices(params))
    return np.roots(np.poly(A - B @ np.reshape(K, (1, 4))))
