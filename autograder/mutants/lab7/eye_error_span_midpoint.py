"""Mutant: the midpoint of the first and last ball pixel, wrong when a hand splits the ball's image."""
MUTATES = "eye_angle_error"

import math

import numpy as np


def eye_angle_error(image):
    ball = np.flatnonzero(np.asarray(image) == 1)
    if ball.size == 0:
        return None
    u = (ball[0] + ball[-1] + 1) / 2
    return math.atan2(u - 64.0, 64.0)
