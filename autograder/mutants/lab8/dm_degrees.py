"""Mutant: the phase margin is divided by the crossover in degrees, not radians."""
MUTATES = "delay_margin"


def delay_margin(num, den):
    pm, wc = phase_margin(num, den)
    return pm / wc
