"""Alternative: the ball's centre as a weighted mean over all pixel centres, in float32, np.float32 returned."""
ALTERNATIVE = "eye_angle_error"

import numpy as np


def eye_angle_error(image):
    weights = (np.asarray(image) == 1).astype(np.float32)
    if weights.sum() == 0:
        return None
    centres = np.arange(128, dtype=np.float32) + np.float32(0.5)
    u = (weights * centres).sum() / weights.sum()
    return np.arctan2(u - np.float32(64), np.float32(64))
