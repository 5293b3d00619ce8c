"""Mutant: `return error or None`, so a centred ball (error 0.0) reads as no ball."""
MUTATES = "eye_angle_error"

import math

import numpy as np


def eye_angle_error(image):
    ball = np.flatnonzero(np.asarray(image) == 1)
    if ball.size == 0:
        return None
    return math.atan2(ball.mean() + 0.5 - 64.0, 64.0) or None
