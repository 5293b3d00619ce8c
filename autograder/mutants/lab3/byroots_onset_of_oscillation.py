"""Mutant: returns the delay at which the rightmost root becomes complex (oscillation), not where it crosses Re s = 0."""
MUTATES = "critical_delay_by_roots"

import numpy as np
from scipy import optimize


def critical_delay_by_roots(a, K):
    imag = lambda t0: abs(rightmost_delay_roots(a, K, t0, 1)[0].imag) - 1e-6
    if imag(1e-6) > 0:
        return 0.0
    grid = np.geomspace(1e-3, 100.0 / np.sqrt(K) + 100.0 / a, 80)
    previous = 1e-6
    for t0 in grid:
        if imag(t0) > 0:
            return optimize.brentq(imag, previous, t0, xtol=1e-12)
        previous = t0
    return np.nan
