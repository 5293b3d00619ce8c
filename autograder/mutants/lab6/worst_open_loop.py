"""Mutant: the gains are left out, so the open-loop poles of each plant are examined."""
MUTATES = "worst_real_parts"

import numpy as np
from course.models.flexible_joint import FlexibleJoint


def worst_real_parts(params, K, k_values):
    plant = FlexibleJoint(**{key: params[key] for key in ("m", "b", "k", "d_q", "d_theta")})
    return np.array([np.linalg.eigvals(plant.with_parameters(k=k).A).real.max() for k in k_values])
