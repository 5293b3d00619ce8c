"""Mutant: PM = angle(L) + 180 deg without wrapping, which is near 360 when the margin is negative."""
MUTATES = "phase_margin"
import math

import numpy as np
from scipy import optimize


def phase_margin(num, den):
    def log_mag(w):
        return math.log(abs(freq_response(num, den, np.array([w]))[0]))

    lo = hi = 1.0
    while log_mag(lo) <= 0:
        lo /= 2.0
    while log_mag(hi) >= 0:
        hi *= 2.0
    wc = optimize.brentq(log_mag, lo, hi, xtol=1e-15, rtol=1e-13)
    L = freq_response(num, den, np.array([wc]))[0]
    return float(np.degrees(np.angle(L)) + 180.0), float(wc)
