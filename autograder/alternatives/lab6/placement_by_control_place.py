"""Alternative: the gains from control.place with the four target poles (no coefficient matching)."""
ALTERNATIVE = "placement_gains"

import control
import numpy as np


def placement_gains(params, omega1, omega2, xi1, xi2):
    A, B = flexible_joint_matrices(params)
    poles = np.concatenate([np.roots([1, 2 * xi1 * omega1, omega1 ** 2]), np.roots([1, 2 * xi2 * omega2, omega2 ** 2])])
    return np.ravel(control.place(A, B, poles))
