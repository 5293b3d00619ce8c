"""Mutant: samples once per period of omega_max, T = 2 pi / omega_max (the factor 2 of Nyquist forgotten)."""
MUTATES = "nyquist_period"
import math


def nyquist_period(omega_max):
    return 2.0 * math.pi / omega_max
