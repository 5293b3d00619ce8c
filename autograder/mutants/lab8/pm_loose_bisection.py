"""Mutant: the bisection stops when the bracket is 1 % wide, so the crossover is only roughly right."""
MUTATES = "phase_margin"
import math

import numpy as np


def phase_margin(num, den):
    def log_mag(w):
        return math.log(abs(freq_response(num, den, np.array([w]))[0]))

    lo = hi = 1.0
    while log_mag(lo) <= 0:
        lo /= 2.0
    while log_mag(hi) >= 0:
        hi *= 2.0
    while hi / lo > 1.01:
        mid = math.sqrt(lo * hi)
        lo, hi = (mid, hi) if log_mag(mid) > 0 else (lo, mid)
    wc = lo
    return float(np.degrees(np.angle(-freq_response(num, den, np.array([wc]))[0]))), float(wc)
