"""Alternative: C = K (s/z + 1)/(s/p + 1) with z, p from sec and tan, returned as numpy arrays."""
ALTERNATIVE = "lead_compensator"
import math

import numpy as np


def lead_compensator(num, den, phase_margin, crossover, delay):
    L = freq_response(num, den, np.array([crossover]))[0] * np.exp(-1j * crossover * delay)
    phase = math.degrees(math.atan2(L.imag, L.real))
    if phase > 0:           # -180 deg minus a little delay comes back as positive
        phase -= 360.0
    phi = math.radians(phase_margin - 180.0 - phase)
    z = crossover * (1.0 / math.cos(phi) - math.tan(phi))
    p = crossover * (1.0 / math.cos(phi) + math.tan(phi))
    lead = (1j * crossover / z + 1) / (1j * crossover / p + 1)
    K = 1.0 / abs(lead * L)
    return np.array([K / z, K]), np.array([1.0 / p, 1.0])
