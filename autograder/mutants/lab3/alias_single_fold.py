"""Mutant: folds once about fs/2 (fs - f above the Nyquist frequency), wrong above fs."""
MUTATES = "alias_frequency"
import numpy as np


def alias_frequency(f, fs):
    f = np.asarray(f, dtype=float)
    return np.where(f > fs / 2, fs - f, f)
