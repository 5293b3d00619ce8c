"""Alternative: state-space model (current, speed, angle) converted with control.ss2tf; L = 0 eliminates the current."""
ALTERNATIVE = "motor_transfer_functions"
import control
import numpy as np


def motor_transfer_functions(R, L, Kt, J, B):
    Kb = Kt
    if L > 0:
        A = np.array([[-R / L, -Kb / L, 0.0], [Kt / J, -B / J, 0.0], [0.0, 1.0, 0.0]])
        Bm = np.array([[1.0 / L], [0.0], [0.0]])
        speed_row, angle_row = [[0.0, 1.0, 0.0]], [[0.0, 0.0, 1.0]]
    else:
        # i = (V - Kb w)/R: J w' = -(B + Kt Kb / R) w + Kt V / R
        A = np.array([[-(B + Kt * Kb / R) / J, 0.0], [1.0, 0.0]])
        Bm = np.array([[Kt / (R * J)], [0.0]])
        speed_row, angle_row = [[1.0, 0.0]], [[0.0, 1.0]]
    speed = control.ss2tf(control.ss(A, Bm, speed_row, 0.0))
    angle = control.ss2tf(control.ss(A, Bm, angle_row, 0.0))
    return (speed, angle)
