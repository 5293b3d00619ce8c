"""Mutant: x_des = [q_des, 0, 0, 0] -- the motor is told to stay at zero while the link moves."""
MUTATES = "setpoint_response"

import numpy as np
import scipy.linalg
from course.models.flexible_joint import FlexibleJoint


def setpoint_response(params, K, q_des, t):
    plant = FlexibleJoint(**{key: params[key] for key in ("m", "b", "k", "d_q", "d_theta")})
    K = np.asarray(K, dtype=float).reshape(4)
    x_des = np.array([q_des, 0.0, 0.0, 0.0])
    # u = -K (x - x_des) is a constant input K x_des on top of u = -K x
    A_cl = plant.closed_loop_A(K)
    x, x_now = [], np.zeros(4)
    t = np.asarray(t, dtype=float)
    aug = np.zeros((5, 5))
    aug[:4, :4], aug[:4, 4] = A_cl, (plant.B @ K[None, :] @ x_des)
    for ti in t:
        x.append((scipy.linalg.expm(aug * ti) @ np.r_[x_now, 1.0])[:4])
    x = np.array(x)
    return x, -(x - x_des) @ K
