"""Mutant: the real stiffness is never used (the poles of the design plant are returned)."""
MUTATES = "perturbed_poles"

import numpy as np
from course.models.flexible_joint import FlexibleJoint


def perturbed_poles(params, K, k_real):
    plant = FlexibleJoint(**{key: params[key] for key in ("m", "b", "k", "d_q", "d_theta")})
    return plant.closed_loop_poles(K)
