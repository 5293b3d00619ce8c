"""Mutant: the Riccati equation solved with A^T in place of A."""
MUTATES = "lqr_gains"

import numpy as np
import scipy.linalg
from course.models.flexible_joint import FlexibleJoint


def lqr_gains(params, Q, R):
    plant = FlexibleJoint(**{key: params[key] for key in ("m", "b", "k", "d_q", "d_theta")})
    R = np.atleast_2d(float(R))
    S = scipy.linalg.solve_continuous_are(plant.A.T, plant.B, np.asarray(Q, dtype=float), R)
    return np.linalg.solve(R, plant.B.T @ S).ravel()
