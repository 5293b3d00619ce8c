"""Mutant: returns |L(j omega)| and drops the phase."""
MUTATES = "freq_response"
import numpy as np


def freq_response(num, den, omega):
    s = 1j * np.asarray(omega, dtype=float)
    return np.abs(np.polyval(num, s) / np.polyval(den, s)).astype(complex)
