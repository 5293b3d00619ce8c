"""Mutant: the lead angle in degrees is passed to math.sin."""
MUTATES = "lead_compensator"
import math

import numpy as np


def lead_compensator(num, den, phase_margin, crossover, delay):
    L = freq_response(num, den, np.array([crossover]))[0]
    phase = np.degrees(np.angle(L)) - np.degrees(crossover * delay)
    phi = phase_margin - 180.0 - phase
    alpha = abs((1.0 + math.sin(phi)) / (1.0 - math.sin(phi)))
    z, p = crossover / math.sqrt(alpha), crossover * math.sqrt(alpha)
    if z > p:
        z, p = p, z
    k = 1.0 / (abs(L) * abs((1j * crossover + z) / (1j * crossover + p)))
    return [k, k * z], [1.0, p]
