"""Alternative: poles as eigenvalues of the companion matrix of the expanded polynomial, written by hand."""
ALTERNATIVE = "closed_loop_poles"
import math

import numpy as np


def closed_loop_poles(arm, r, gains):
    J, B, k = arm["J"], arm["B"], arm["mgl"] * math.cos(r)
    Kp, Ki, Kd, Tf = gains["Kp"], gains["Ki"], gains["Kd"], gains["Tf"]
    if Tf == 0:
        c = [J, B + Kd, k + Kp, Ki]
    else:
        c = [J * Tf, J + B * Tf, B + k * Tf + Kp * Tf + Kd, k + Kp + Ki * Tf, Ki]
    c = np.array(c) / c[0]
    n = len(c) - 1
    companion = np.zeros((n, n))
    companion[0, :] = -c[1:]
    companion[1:, :-1] = np.eye(n - 1)
    return list(np.linalg.eigvals(companion))
