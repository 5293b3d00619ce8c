"""Mutant: K = B^T S, the factor R^-1 forgotten."""
MUTATES = "lqr_gains"

import numpy as np
import scipy.linalg
from course.models.flexible_joint import FlexibleJoint


def lqr_gains(params, Q, R):
    plant = FlexibleJoint(**{key: params[key] for key in ("m", "b", "k", "d_q", "d_theta")})
    S = scipy.linalg.solve_continuous_are(plant.A, plant.B, np.asarray(Q, dtype=float), np.atleast_2d(float(R)))
    return (plant.B.T @ S).ravel()
