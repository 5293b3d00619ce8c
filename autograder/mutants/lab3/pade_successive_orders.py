"""Mutant: stops when two successive Padé orders agree to tol, instead of comparing with the true root."""
MUTATES = "pade_order_needed"

import control
import numpy as np


def pade_order_needed(a, K, t0, tol):
    def rightmost(m):
        num, den = control.pade(t0, m)
        r = np.roots(np.polyadd(np.polymul([1.0, a, 0.0], den), K * np.asarray(num)))
        return r[np.argmax(r.real)]

    previous = rightmost(1)
    for m in range(2, 30):
        current = rightmost(m)
        if abs(current - previous) <= tol:
            return m
        previous = current
    return 30
