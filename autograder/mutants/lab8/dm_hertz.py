"""Mutant: the crossover is converted to Hz before dividing."""
MUTATES = "delay_margin"
import math


def delay_margin(num, den):
    pm, wc = phase_margin(num, den)
    return math.radians(pm) / (wc / (2 * math.pi))
