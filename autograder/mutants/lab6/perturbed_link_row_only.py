"""Mutant: k_real replaces the stiffness in the link's equation only, not in the motor's."""
MUTATES = "perturbed_poles"

import numpy as np
from course.models.flexible_joint import FlexibleJoint


def perturbed_poles(params, K, k_real):
    plant = FlexibleJoint(**{key: params[key] for key in ("m", "b", "k", "d_q", "d_theta")})
    A = plant.A.copy()
    A[1, 0], A[1, 2] = -k_real / params["m"], k_real / params["m"]
    return np.linalg.eigvals(A - plant.B @ np.asarray(K, dtype=float).reshape(1, 4))
