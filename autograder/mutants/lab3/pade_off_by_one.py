"""Mutant: increments the order before returning it, so it reports one order too many."""
MUTATES = "pade_order_needed"

import control
import numpy as np


def pade_order_needed(a, K, t0, tol):
    true = rightmost_delay_roots(a, K, t0, n=1)[0]
    m = 1
    while True:
        num, den = control.pade(t0, m)
        approx = np.roots(np.polyadd(np.polymul([1.0, a, 0.0], den), K * np.asarray(num)))
        m += 1
        if np.min(np.abs(approx - true)) <= tol or m > 30:
            return m
