"""Mutant: divides the phase margin in degrees by the crossover frequency in rad/s."""
MUTATES = "critical_delay_phase_margin"

import math


def critical_delay_phase_margin(a, K):
    w_c = math.sqrt((math.sqrt(a**4 + 4 * K**2) - a**2) / 2)
    phase_margin = math.degrees(math.pi / 2 - math.atan(w_c / a))
    return phase_margin / w_c, w_c
