"""Mutant: the smallest real part of the poles is returned instead of the largest."""
MUTATES = "worst_real_parts"

import numpy as np
from course.models.flexible_joint import FlexibleJoint


def worst_real_parts(params, K, k_values):
    plant = FlexibleJoint(**{key: params[key] for key in ("m", "b", "k", "d_q", "d_theta")})
    return np.array([plant.with_parameters(k=k).closed_loop_poles(K).real.min() for k in k_values])
