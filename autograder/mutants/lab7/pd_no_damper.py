"""Mutant: the damper is left out (a P law only)."""
MUTATES = "pd_torque"

import numpy as np


def pd_torque(kp, kd, theta_ref, theta, theta_dot):
    return kp * (np.asarray(theta_ref) - np.asarray(theta)) + 0.0 * np.asarray(theta_dot)
