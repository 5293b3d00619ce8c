"""Mutant: the best ratio found by a bounded search over reductions 1:1 to 1000:1 (eta in [1e-3, 1])."""
MUTATES = "best_gear_ratio"
from scipy import optimize


def best_gear_ratio(J_motor, J_load):
    accel = lambda eta: -eta / (J_motor + eta**2 * J_load)
    return float(optimize.minimize_scalar(accel, bounds=(1e-3, 1.0), method="bounded",
                                          options={"xatol": 1e-12}).x)
