"""Alternative: the state as a dict, the limit with numpy.clip, the output as a numpy float."""
ALTERNATIVE = "pid_step"
import numpy as np


def pid_step(params, state, r, y):
    s = {"integral": 0.0, "derivative": 0.0, "last_y": y} if state is None else dict(state)
    e = r - y
    s["derivative"] = (params["Tf"] * s["derivative"] - params["Kd"] * (y - s["last_y"])) / (params["Tf"] + params["Ts"])
    v = params["Kp"] * e + s["integral"] + s["derivative"]
    u = np.clip(v, -params["u_max"], params["u_max"])
    s["integral"] += params["Ts"] * params["Ki"] * e + params["Ts"] / params["Tt"] * (u - v)
    s["last_y"] = y
    return np.float64(u), s
