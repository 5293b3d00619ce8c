"""Mutant: the tolerance read as relative to |s| (fraction of the root) instead of an absolute distance."""
MUTATES = "pade_order_needed"
import control
import numpy as np

def pade_order_needed(a, K, t0, tol):
    """Return the smallest Padé order m whose closed-loop roots include one within tol of the true rightmost root."""
    true = rightmost_delay_roots(a, K, t0, n=1)[0]
    for m in range(1, 30):
        num, den = control.pade(t0, m)
        approx = np.roots(np.polyadd(np.polymul([1.0, a, 0.0], den), K * np.asarray(num)))
        if np.min(np.abs(approx - true)) <= tol * abs(true):
            return m
    raise ValueError("tolerance not reached")
