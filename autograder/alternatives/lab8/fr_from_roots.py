"""Alternative: L(j w) from the roots, k * prod(j w - zeros) / prod(j w - poles)."""
ALTERNATIVE = "freq_response"
import numpy as np


def freq_response(num, den, omega):
    num, den = np.trim_zeros(np.asarray(num, float), "f"), np.trim_zeros(np.asarray(den, float), "f")
    s = 1j * np.asarray(omega, dtype=float)
    value = np.full(s.shape, num[0] / den[0], dtype=complex)
    for z in np.roots(num):
        value *= s - z
    for p in np.roots(den):
        value /= s - p
    return value
