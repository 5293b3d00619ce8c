"""Alternative: scipy.integrate.solve_ivp (LSODA, default tolerances) on x' = A x + B u, u = -K (x - x_des)."""
ALTERNATIVE = "setpoint_response"

import numpy as np
from scipy.integrate import solve_ivp


def setpoint_response(params, K, q_des, t):
    A, B = flexible_joint_matrices(params)
    K = np.asarray(K, dtype=float).ravel()
    x_des = np.array([q_des, 0.0, q_des, 0.0])
    t = np.asarray(t, dtype=float)
    sol = solve_ivp(lambda _t, x: A @ x + B[:, 0] * (-K @ (x - x_des)), (t[0], t[-1]), np.zeros(4), t_eval=t,
                    method="LSODA")
    x = sol.y.T
    return x, -(x - x_des) @ K
