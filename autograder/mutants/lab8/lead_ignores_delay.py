"""Mutant: the lead is designed as if there were no delay in the loop."""
MUTATES = "lead_compensator"
import math

import numpy as np


def lead_compensator(num, den, phase_margin, crossover, delay):
    L = freq_response(num, den, np.array([crossover]))[0]
    phi = math.radians(phase_margin - 180.0 - np.degrees(np.angle(L)))
    alpha = (1.0 + math.sin(phi)) / (1.0 - math.sin(phi))
    z, p = crossover / math.sqrt(alpha), crossover * math.sqrt(alpha)
    k = 1.0 / (abs(L) * abs((1j * crossover + z) / (1j * crossover + p)))
    return [k, k * z], [1.0, p]
