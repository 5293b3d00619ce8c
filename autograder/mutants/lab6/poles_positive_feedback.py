"""Mutant: the closed loop taken as A + B K (positive feedback)."""
MUTATES = "closed_loop_poles"

import numpy as np
from course.models.flexible_joint import FlexibleJoint


def closed_loop_poles(params, K):
    plant = FlexibleJoint(**{key: params[key] for key in ("m", "b", "k", "d_q", "d_theta")})
    return np.linalg.eigvals(plant.A + plant.B @ np.asarray(K, dtype=float).reshape(1, 4))
