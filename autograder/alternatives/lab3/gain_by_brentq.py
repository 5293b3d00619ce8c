"""Alternative: K_max as the root of (spectral radius - 1) with scipy's brentq after bracketing by doubling."""
ALTERNATIVE = "largest_stable_gain"
import control
import numpy as np
from scipy import optimize


def largest_stable_gain(a, T, d):
    G = control.sample_system(control.tf([1.0], [1.0, a, 0.0]), T, method="zoh")
    num, den = np.ravel(G.num[0][0]), np.ravel(G.den[0][0])
    radius = lambda K: np.max(np.abs(np.roots(np.polyadd(np.polymul(den, [1.0] + [0.0] * d), K * num)))) - 1.0
    hi = 1.0
    while radius(hi) < 0:
        hi *= 2.0
    return optimize.brentq(radius, hi / 2.0 if radius(hi / 2.0) < 0 else 1e-12, hi, xtol=1e-14, rtol=1e-13)
