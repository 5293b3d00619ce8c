"""Mutant: tracks the roots of a first-order Padé model instead of the true roots."""
MUTATES = "critical_delay_by_roots"

import control
import numpy as np
from scipy import optimize


def critical_delay_by_roots(a, K):
    def growth(t0):
        num, den = control.pade(t0, 1)
        return np.max(np.roots(np.polyadd(np.polymul([1.0, a, 0.0], den), K * np.asarray(num))).real)

    grid = np.geomspace(1e-3, 100.0 / np.sqrt(K) + 100.0 / a, 80)
    previous = 1e-6
    for t0 in grid:
        if growth(t0) > 0:
            return optimize.brentq(growth, previous, t0, xtol=1e-12)
        previous = t0
    return np.nan
