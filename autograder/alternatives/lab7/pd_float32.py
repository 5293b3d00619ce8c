"""Alternative: the PD law computed in float32 (right to about 1e-7 relative)."""
ALTERNATIVE = "pd_torque"

import numpy as np


def pd_torque(kp, kd, theta_ref, theta, theta_dot):
    f = lambda v: np.asarray(v, dtype=np.float32)
    return (f(kp) * (f(theta_ref) - f(theta)) - f(kd) * f(theta_dot)).astype(np.float32)
