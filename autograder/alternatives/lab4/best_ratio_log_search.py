"""Alternative: a numerical search for the best ratio over log(eta) on a wide bracket (the lab allows 0.01 %)."""
ALTERNATIVE = "best_gear_ratio"
import math

from scipy import optimize


def best_gear_ratio(J_motor, J_load):
    def minus_accel(log_eta):
        eta = math.exp(log_eta)
        return -eta / (J_motor + eta**2 * J_load)

    centre = 0.5 * math.log(J_motor / J_load)            # a bracket around the balance of the inertias
    res = optimize.minimize_scalar(minus_accel, bracket=(centre - 5.0, centre + 5.0), tol=1e-12)
    return math.exp(res.x)
