"""Mutant: forgets the -90 degrees of the integrator, so the phase margin is pi - atan(w_c/a)."""
MUTATES = "critical_delay_phase_margin"

import math


def critical_delay_phase_margin(a, K):
    w_c = math.sqrt((math.sqrt(a**4 + 4 * K**2) - a**2) / 2)
    phase_margin = math.pi - math.atan(w_c / a)
    return phase_margin / w_c, w_c
