"""Alternative: q2 = atan2(+-sqrt(1 - c^2), c) with numpy, returning an array."""
ALTERNATIVE = "arm_inverse_kinematics"

import numpy as np


def arm_inverse_kinematics(x, y, elbow):
    l1 = l2 = 0.5
    c2 = np.clip((x * x + y * y - l1 ** 2 - l2 ** 2) / (2 * l1 * l2), -1.0, 1.0)
    s2 = np.sqrt(1.0 - c2 ** 2) * (1.0 if elbow == "down" else -1.0)
    q2 = np.arctan2(s2, c2)
    return np.array([np.arctan2(y, x) - np.arctan2(l2 * s2, l1 + l2 * c2), q2])
