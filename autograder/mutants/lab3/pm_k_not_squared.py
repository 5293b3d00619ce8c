"""Mutant: an algebra slip in |L(j w)| = 1 leaves K unsquared: w^2 = (sqrt(a^4 + 4 K) - a^2) / 2."""
MUTATES = "critical_delay_phase_margin"

import math


def critical_delay_phase_margin(a, K):
    w_c = math.sqrt((math.sqrt(a**4 + 4 * K) - a**2) / 2)
    phase_margin = math.pi / 2 - math.atan(w_c / a)
    return phase_margin / w_c, w_c
