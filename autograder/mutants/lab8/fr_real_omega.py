"""Mutant: the polynomials are evaluated at s = omega instead of s = j omega."""
MUTATES = "freq_response"
import numpy as np


def freq_response(num, den, omega):
    s = np.asarray(omega, dtype=float).astype(complex)
    return np.polyval(num, s) / np.polyval(den, s)
