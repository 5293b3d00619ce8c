"""Mutant: off by one in the delay, the poles of z^(d-1) den(z) + K num(z)."""
MUTATES = "largest_stable_gain"

import control
import numpy as np


def largest_stable_gain(a, T, d):
    plant = control.sample_system(control.tf([1.0], [1.0, a, 0.0]), T, method="zoh")
    num, den = np.ravel(plant.num[0][0]), np.ravel(plant.den[0][0])
    den_delayed = np.concatenate([den, np.zeros(max(d - 1, 0))])
    stable = lambda K: np.max(np.abs(np.roots(np.polyadd(den_delayed, K * num)))) < 1
    lo, hi = 0.0, 1.0
    while stable(hi):
        lo, hi = hi, 2 * hi
    while hi - lo > 1e-10 * hi:
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if stable(mid) else (lo, mid)
    return (lo + hi) / 2
