"""Mutant: returns the first delay of a coarse grid at which the loop is unstable, without refining it."""
MUTATES = "critical_delay_by_roots"

import numpy as np


def critical_delay_by_roots(a, K):
    for t0 in np.arange(0.05, 200.0, 0.05):
        if rightmost_delay_roots(a, K, t0, 1)[0].real > 0:
            return t0
    return np.nan
