"""Alternative: the two rays intersected with np.linalg.solve on the 2 x 2 system."""
ALTERNATIVE = "triangulate"

import numpy as np


def triangulate(gamma_left, gamma_right):
    b = 0.08
    M = np.array([[np.cos(gamma_left), -np.cos(gamma_right)], [np.sin(gamma_left), -np.sin(gamma_right)]])
    lam_left, _ = np.linalg.solve(M, np.array([0.0, -2 * b]))
    return np.array([lam_left * np.cos(gamma_left), b + lam_left * np.sin(gamma_left)])
