"""Alternative: no-load speed and stall torque from numpy.linalg.solve of the steady equations."""
ALTERNATIVE = ("no_load_speed", "stall_torque")
import numpy as np


def no_load_speed(V, R, Kt, B):
    # unknowns (I, w): R I + Kt w = V ;  Kt I - B w = 0
    current, speed = np.linalg.solve([[R, Kt], [Kt, -B]], [V, 0.0])
    return speed


def stall_torque(V, R, Kt):
    current = np.linalg.solve([[R]], [V])[0]
    return np.float64(Kt * current)
