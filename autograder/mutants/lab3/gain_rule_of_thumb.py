"""Mutant: uses the continuous loop with delay dT + T/2 instead of the sampled loop."""
MUTATES = "largest_stable_gain"

import math

from scipy import optimize


def largest_stable_gain(a, T, d):
    def t_crit(k):
        w_c = math.sqrt((math.sqrt(a**4 + 4 * k**2) - a**2) / 2)
        return (math.pi / 2 - math.atan(w_c / a)) / w_c

    return optimize.brentq(lambda k: t_crit(k) - (d * T + T / 2), 1e-9, 1e9)
