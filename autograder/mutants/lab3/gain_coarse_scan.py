"""Mutant: scans K on a coarse grid and returns the last stable grid value, without bisection."""
MUTATES = "largest_stable_gain"

import control
import numpy as np


def largest_stable_gain(a, T, d):
    plant = control.sample_system(control.tf([1.0], [1.0, a, 0.0]), T, method="zoh")
    num, den = np.ravel(plant.num[0][0]), np.ravel(plant.den[0][0])
    den_delayed = np.concatenate([den, np.zeros(d)])
    K = 0.0
    while np.max(np.abs(np.roots(np.polyadd(den_delayed, (K + 0.05) * num)))) < 1:
        K += 0.05
    return K
