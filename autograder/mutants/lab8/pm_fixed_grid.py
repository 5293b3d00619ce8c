"""Mutant: the crossover is the nearest point of a fixed grid from 0.01 to 100 rad/s, not a solved root."""
MUTATES = "phase_margin"
import numpy as np


def phase_margin(num, den):
    w = np.logspace(-2, 2, 2001)
    L = freq_response(num, den, w)
    i = int(np.argmin(np.abs(np.abs(L) - 1.0)))
    return float(np.degrees(np.angle(-L[i]))), float(w[i])
