"""Mutant: the alias taken as f mod fs, without folding the upper half back into [0, fs/2]."""
MUTATES = "alias_frequency"
import numpy as np


def alias_frequency(f, fs):
    return np.mod(np.asarray(f, dtype=float), fs)
