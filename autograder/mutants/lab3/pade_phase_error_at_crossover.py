"""Mutant: asks for the Padé delay error at the crossover frequency to be below tol, instead of the root error."""
MUTATES = "pade_order_needed"

import math

import control
import numpy as np


def pade_order_needed(a, K, t0, tol):
    w_c = math.sqrt((math.sqrt(a**4 + 4 * K**2) - a**2) / 2)
    for m in range(1, 30):
        num, den = control.pade(t0, m)
        approx = np.polyval(num, 1j * w_c) / np.polyval(den, 1j * w_c)
        if abs(np.exp(-1j * w_c * t0) - approx) <= tol:
            return m
    return 30
