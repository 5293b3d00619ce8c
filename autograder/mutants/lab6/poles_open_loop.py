"""Mutant: returns the eigenvalues of A, forgetting the feedback."""
MUTATES = "closed_loop_poles"

import numpy as np
from course.models.flexible_joint import FlexibleJoint


def closed_loop_poles(params, K):
    plant = FlexibleJoint(**{key: params[key] for key in ("m", "b", "k", "d_q", "d_theta")})
    return np.linalg.eigvals(plant.A)
