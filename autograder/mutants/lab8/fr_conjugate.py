"""Mutant: evaluated at s = -j omega, so the phase has the wrong sign."""
MUTATES = "freq_response"
import numpy as np


def freq_response(num, den, omega):
    s = -1j * np.asarray(omega, dtype=float)
    return np.polyval(num, s) / np.polyval(den, s)
