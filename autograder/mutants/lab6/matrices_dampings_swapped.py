"""Mutant: the link row uses the motor damping and the motor row the link damping."""
MUTATES = "flexible_joint_matrices"

import numpy as np


def flexible_joint_matrices(params):
    m, b, k, d_q, d_theta = (params[key] for key in ("m", "b", "k", "d_q", "d_theta"))
    A = np.array([[0.0, 1.0, 0.0, 0.0],
                  [-k / m, -d_theta / m, k / m, 0.0],
                  [0.0, 0.0, 0.0, 1.0],
                  [k / b, 0.0, -k / b, -d_q / b]])
    B = np.array([[0.0], [0.0], [0.0], [1.0 / b]])
    return A, B
