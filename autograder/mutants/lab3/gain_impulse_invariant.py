"""Mutant: the plant sampled with the impulse-invariant method instead of a zero-order hold."""
MUTATES = "largest_stable_gain"
import control
import numpy as np

def largest_stable_gain(a, T, d):
    """Return the gain K at which the sampled loop with d samples of delay stops being stable."""
    # the loop is stable for 0 < K < K_max, so bisect on whether every pole has |z| < 1.
    plant = control.sample_system(control.tf([1.0], [1.0, a, 0.0]), T, method="impulse")
    num, den = np.ravel(plant.num[0][0]), np.ravel(plant.den[0][0])
    den_delayed = np.concatenate([den, np.zeros(d)])        # z^d den(z)
    stable = lambda K: np.max(np.abs(np.roots(np.polyadd(den_delayed, K * num)))) < 1
    lo, hi = 0.0, 1.0
    while stable(hi):
        lo, hi = hi, 2 * hi
    while hi - lo > 1e-10 * hi:
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if stable(mid) else (lo, mid)
    return (lo + hi) / 2
