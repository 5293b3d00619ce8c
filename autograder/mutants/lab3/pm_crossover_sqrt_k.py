"""Mutant: takes the crossover frequency as sqrt(K), the undamped natural frequency, ignoring a."""
MUTATES = "critical_delay_phase_margin"

import math


def critical_delay_phase_margin(a, K):
    w_c = math.sqrt(K)
    phase_margin = math.pi / 2 - math.atan(w_c / a)
    return phase_margin / w_c, w_c
