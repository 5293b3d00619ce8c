"""Mutant: gains placed with B = [0, 0, 0, 1] (the 1/b of the input forgotten)."""
MUTATES = "placement_gains"

import control as ct
import numpy as np


def placement_gains(params, omega1, omega2, xi1, xi2):
    m, b, k, d_q, d_theta = (params[key] for key in ("m", "b", "k", "d_q", "d_theta"))
    A = np.array([[0.0, 1.0, 0.0, 0.0], [-k / m, -d_q / m, k / m, 0.0],
                  [0.0, 0.0, 0.0, 1.0], [k / b, 0.0, -k / b, -d_theta / b]])
    B = np.array([[0.0], [0.0], [0.0], [1.0]])
    poles = np.concatenate([np.roots([1, 2 * xi1 * omega1, omega1**2]), np.roots([1, 2 * xi2 * omega2, omega2**2])])
    return np.ravel(ct.place(A, B, poles))
