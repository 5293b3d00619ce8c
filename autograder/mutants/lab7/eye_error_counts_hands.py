"""Mutant: every non-background pixel is taken for the ball (the hands too)."""
MUTATES = "eye_angle_error"

import math

import numpy as np


def eye_angle_error(image):
    seen = np.flatnonzero(np.asarray(image) != 0)
    if seen.size == 0:
        return None
    return math.atan2(seen.mean() + 0.5 - 64.0, 64.0)
