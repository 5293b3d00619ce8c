"""Mutant: the coefficient lists are read lowest power first."""
MUTATES = "freq_response"
import numpy as np


def freq_response(num, den, omega):
    s = 1j * np.asarray(omega, dtype=float)
    return np.polyval(list(num)[::-1], s) / np.polyval(list(den)[::-1], s)
