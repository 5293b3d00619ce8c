"""Mutant: the angle is measured the wrong way round (centre minus ball)."""
MUTATES = "eye_angle_error"

import math

import numpy as np


def eye_angle_error(image):
    ball = np.flatnonzero(np.asarray(image) == 1)
    if ball.size == 0:
        return None
    return math.atan2(64.0 - (ball.mean() + 0.5), 64.0)
