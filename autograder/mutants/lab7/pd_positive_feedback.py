"""Mutant: the spring pushes away from the reference (error taken as theta - theta_ref)."""
MUTATES = "pd_torque"

import numpy as np


def pd_torque(kp, kd, theta_ref, theta, theta_dot):
    return kp * (np.asarray(theta) - np.asarray(theta_ref)) - kd * np.asarray(theta_dot)
