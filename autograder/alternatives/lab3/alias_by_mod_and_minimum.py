"""Alternative: r = f mod fs, alias = min(r, fs - r); nyquist_period through f_max in Hz and fs = 2 f_max."""
ALTERNATIVE = ("alias_frequency", "nyquist_period")
import math

import numpy as np


def alias_frequency(f, fs):
    r = np.mod(f, fs)
    return np.minimum(r, fs - r)


def nyquist_period(omega_max):
    f_max = omega_max / (2 * math.pi)
    return 1.0 / (2.0 * f_max)
