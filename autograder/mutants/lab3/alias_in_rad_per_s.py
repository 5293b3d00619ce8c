"""Mutant: the alias returned in rad/s (2 pi f_a) instead of Hz."""
MUTATES = "alias_frequency"
import numpy as np


def alias_frequency(f, fs):
    f = np.asarray(f, dtype=float)
    return 2 * np.pi * np.abs(f - fs * np.round(f / fs))
