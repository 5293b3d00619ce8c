"""Alternative: w_c from numpy.roots of the quadratic in w^2, PM = pi + angle L(j w_c) with cmath; a list is returned."""
ALTERNATIVE = "critical_delay_phase_margin"
import cmath

import numpy as np


def critical_delay_phase_margin(a, K):
    # |L(jw)| = 1  <=>  w^4 + a^2 w^2 - K^2 = 0
    w2 = max(r.real for r in np.roots([1.0, a**2, -K**2]))
    w_c = float(np.sqrt(w2))
    L = K / (1j * w_c * (1j * w_c + a))
    phase_margin = cmath.pi + cmath.phase(L)
    return [phase_margin / w_c, w_c]
