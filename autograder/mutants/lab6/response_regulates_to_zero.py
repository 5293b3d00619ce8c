"""Mutant: u = -K x without the set point, so the joint stays at zero instead of moving to q_des."""
MUTATES = "setpoint_response"

import numpy as np
import scipy.linalg
from course.models.flexible_joint import FlexibleJoint


def setpoint_response(params, K, q_des, t):
    plant = FlexibleJoint(**{key: params[key] for key in ("m", "b", "k", "d_q", "d_theta")})
    K = np.asarray(K, dtype=float).reshape(4)
    A_cl = plant.closed_loop_A(K)
    x = np.array([scipy.linalg.expm(A_cl * ti) @ np.zeros(4) for ti in np.asarray(t, dtype=float)])
    return x, -x @ K
