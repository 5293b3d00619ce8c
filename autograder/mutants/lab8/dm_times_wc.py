"""Mutant: PM times wc instead of PM divided by wc."""
MUTATES = "delay_margin"
import math


def delay_margin(num, den):
    pm, wc = phase_margin(num, den)
    return math.radians(pm) * wc
