"""Mutant: the optimum is taken from a coarse grid search instead of solved for."""
MUTATES = "best_gear_ratio"

import numpy as np


def best_gear_ratio(J_motor, J_load):
    etas = np.linspace(0.001, 1.0, 200)
    acc = etas / (J_motor + etas**2 * J_load)
    return float(etas[np.argmax(acc)])
