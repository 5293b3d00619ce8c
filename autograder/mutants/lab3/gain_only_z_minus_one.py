"""Mutant: assumes the poles leave the unit circle at z = -1 and solves the characteristic polynomial there."""
MUTATES = "largest_stable_gain"

import control
import numpy as np


def largest_stable_gain(a, T, d):
    plant = control.sample_system(control.tf([1.0], [1.0, a, 0.0]), T, method="zoh")
    num, den = np.ravel(plant.num[0][0]), np.ravel(plant.den[0][0])
    z = -1.0
    return float(-(z ** d) * np.polyval(den, z) / np.polyval(num, z))
