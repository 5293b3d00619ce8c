"""Mutant: the LQR gains returned with the sign of u = +K x."""
MUTATES = "lqr_gains"

import control as ct
import numpy as np
from course.models.flexible_joint import FlexibleJoint


def lqr_gains(params, Q, R):
    plant = FlexibleJoint(**{key: params[key] for key in ("m", "b", "k", "d_q", "d_theta")})
    K, _, _ = ct.lqr(plant.A, plant.B, np.asarray(Q, dtype=float), np.atleast_2d(float(R)))
    return -np.ravel(K)
