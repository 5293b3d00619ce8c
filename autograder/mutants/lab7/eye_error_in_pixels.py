"""Mutant: the eye error is returned in pixels instead of radians."""
MUTATES = "eye_angle_error"

import numpy as np


def eye_angle_error(image):
    ball = np.flatnonzero(np.asarray(image) == 1)
    if ball.size == 0:
        return None
    return float(ball.mean() + 0.5 - 64.0)
