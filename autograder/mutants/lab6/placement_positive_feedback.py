"""Mutant: gains for u = +K x (the thesis's alpha) returned where u = -K x is asked for."""
MUTATES = "placement_gains"

import numpy as np
from course.models.flexible_joint import FlexibleJoint


def placement_gains(params, omega1, omega2, xi1, xi2):
    plant = FlexibleJoint(**{key: params[key] for key in ("m", "b", "k", "d_q", "d_theta")})
    return -plant.pole_placement_gains(omega1, omega2, xi1, xi2)
