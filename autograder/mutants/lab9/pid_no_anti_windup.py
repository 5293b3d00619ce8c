"""Mutant: no anti-windup: the integrator keeps integrating while the torque is limited."""
MUTATES = "pid_step"
import math

import numpy as np


def pid_step(params, state, r, y):
    if state is None:
        I, D, y_prev = 0.0, 0.0, y
    else:
        I, D, y_prev = state
    Ts, Tf = params["Ts"], params["Tf"]
    e = r - y
    D = (Tf * D - params["Kd"] * (y - y_prev)) / (Tf + Ts)
    v = params["Kp"] * e + I + D
    u = min(max(v, -params["u_max"]), params["u_max"])
    I = I + Ts * (params["Ki"] * e)
    return float(u), (I, D, y)
