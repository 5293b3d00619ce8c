"""Mutant: the delay that turns the phase at crossover all the way to -360 deg (180 + PM used instead of PM)."""
MUTATES = "delay_margin"
import math


def delay_margin(num, den):
    pm, wc = phase_margin(num, den)
    return math.radians(180.0 + pm) / wc
