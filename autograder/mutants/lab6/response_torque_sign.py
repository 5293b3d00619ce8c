"""Mutant: the states are right but the torque is reported as +K (x - x_des)."""
MUTATES = "setpoint_response"

import numpy as np
from course.models.flexible_joint import FlexibleJoint


def setpoint_response(params, K, q_des, t):
    plant = FlexibleJoint(**{key: params[key] for key in ("m", "b", "k", "d_q", "d_theta")})
    out = plant.setpoint_response(K, q_des, t)
    return out.x, -out.u
