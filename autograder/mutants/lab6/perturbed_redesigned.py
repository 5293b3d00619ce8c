"""Mutant: the gains are recomputed for the real plant, so the poles are always the target ones."""
MUTATES = "perturbed_poles"

import numpy as np
import control as ct
from course.models.flexible_joint import FlexibleJoint


def perturbed_poles(params, K, k_real):
    design = FlexibleJoint(**{key: params[key] for key in ("m", "b", "k", "d_q", "d_theta")})
    wanted = design.closed_loop_poles(K)            # the poles the design was meant to have
    real = design.with_parameters(k=k_real)
    K_new = np.ravel(ct.place(real.A, real.B, wanted))
    return real.closed_loop_poles(K_new)
