"""Mutant: the damper pushes along the motion (wrong sign of the D term)."""
MUTATES = "pd_torque"

import numpy as np


def pd_torque(kp, kd, theta_ref, theta, theta_dot):
    return kp * (np.asarray(theta_ref) - np.asarray(theta)) + kd * np.asarray(theta_dot)
