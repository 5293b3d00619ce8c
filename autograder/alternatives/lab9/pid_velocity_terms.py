"""Alternative: the filter written as a weighted average, the limit with if/else, the state as a list."""
ALTERNATIVE = "pid_step"


def pid_step(params, state, r, y):
    if state is None:
        state = [0.0, 0.0, y]
    I, D, y_prev = state
    Ts, Tf = params["Ts"], params["Tf"]
    alpha = Tf / (Tf + Ts)                       # filter memory
    D = alpha * D - params["Kd"] / (Tf + Ts) * (y - y_prev)
    e = r - y
    v = params["Kp"] * e + I + D
    if v > params["u_max"]:
        u = params["u_max"]
    elif v < -params["u_max"]:
        u = -params["u_max"]
    else:
        u = v
    I += Ts * params["Ki"] * e
    I -= Ts * (v - u) / params["Tt"]
    return u, [I, D, y]
