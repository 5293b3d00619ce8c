"""Mutant: B K built the wrong way round, as K^T B^T (np.outer(K, B))."""
MUTATES = "closed_loop_poles"

import numpy as np
from course.models.flexible_joint import FlexibleJoint


def closed_loop_poles(params, K):
    plant = FlexibleJoint(**{key: params[key] for key in ("m", "b", "k", "d_q", "d_theta")})
    return np.linalg.eigvals(plant.A - np.outer(np.asarray(K, dtype=float), plant.B.ravel()))
