"""Mutant: the denominator is divided by its leading coefficient but the numerator is not."""
MUTATES = "freq_response"
import numpy as np


def freq_response(num, den, omega):
    s = 1j * np.asarray(omega, dtype=float)
    den = np.asarray(den, dtype=float)
    return np.polyval(num, s) / np.polyval(den / den[0], s)
