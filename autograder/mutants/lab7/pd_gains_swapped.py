"""Mutant: kp multiplies the velocity and kd the position error (gains swapped)."""
MUTATES = "pd_torque"

import numpy as np


def pd_torque(kp, kd, theta_ref, theta, theta_dot):
    return kd * (np.asarray(theta_ref) - np.asarray(theta)) - kp * np.asarray(theta_dot)
