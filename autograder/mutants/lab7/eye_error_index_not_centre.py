"""Mutant: pixel indices are used as coordinates (the half pixel to each pixel's centre is forgotten)."""
MUTATES = "eye_angle_error"

import math

import numpy as np


def eye_angle_error(image):
    ball = np.flatnonzero(np.asarray(image) == 1)
    if ball.size == 0:
        return None
    return math.atan2(ball.mean() - 64.0, 64.0)
