"""Mutant: the state ordered [theta, theta', q, q'] (motor first) instead of the lab's [q, q', theta, theta']."""
MUTATES = "flexible_joint_matrices"

import numpy as np


def flexible_joint_matrices(params):
    m, b, k, d_q, d_theta = (params[key] for key in ("m", "b", "k", "d_q", "d_theta"))
    A = np.array([[0.0, 1.0, 0.0, 0.0],
                  [-k / b, -d_theta / b, k / b, 0.0],
                  [0.0, 0.0, 0.0, 1.0],
                  [k / m, 0.0, -k / m, -d_q / m]])
    B = np.array([[0.0], [1.0 / b], [0.0], [0.0]])
    return A, B
