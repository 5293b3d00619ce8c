"""Mutant: the largest pole magnitude |p| is returned instead of the largest real part."""
MUTATES = "worst_real_parts"

import numpy as np
from course.models.flexible_joint import FlexibleJoint


def worst_real_parts(params, K, k_values):
    plant = FlexibleJoint(**{key: params[key] for key in ("m", "b", "k", "d_q", "d_theta")})
    return np.array([np.abs(plant.with_parameters(k=k).closed_loop_poles(K)).max() for k in k_values])
