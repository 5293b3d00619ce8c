"""Mutant: derivative of the error instead of the measurement (a kick when r steps)."""
MUTATES = "pid_step"


def pid_step(params, state, r, y):
    e = r - y
    if state is None:
        I, D, e_prev = 0.0, 0.0, 0.0        # the error was 0 before the reference stepped
    else:
        I, D, e_prev = state
    Ts, Tf = params["Ts"], params["Tf"]
    D = (Tf * D + params["Kd"] * (e - e_prev)) / (Tf + Ts)
    v = params["Kp"] * e + I + D
    u = min(max(v, -params["u_max"]), params["u_max"])
    I = I + Ts * (params["Ki"] * e + (u - v) / params["Tt"])
    return float(u), (I, D, e)
