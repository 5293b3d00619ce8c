"""Mutant: ignores the derivative filter (Tf treated as 0)."""
MUTATES = "pid_step"
import math

import numpy as np


def pid_step(params, state, r, y):
    if state is None:
        I, D, y_prev = 0.0, 0.0, y
    else:
        I, D, y_prev = state
    Ts, Tf = params["Ts"], 0.0
    e = r - y
    D = (Tf * D - params["Kd"] * (y - y_prev)) / (Tf + Ts)
    v = params["Kp"] * e + I + D
    u = min(max(v, -params["u_max"]), params["u_max"])
    I = I + Ts * (params["Ki"] * e + (u - v) / params["Tt"])
    return float(u), (I, D, y)
