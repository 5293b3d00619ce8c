"""Alternative: the alias from the phase advance per sample, |angle(exp(2 pi j f / fs))| fs / (2 pi)."""
ALTERNATIVE = "alias_frequency"
import numpy as np


def alias_frequency(f, fs):
    return np.abs(np.angle(np.exp(2j * np.pi * np.asarray(f, dtype=float) / fs))) * fs / (2 * np.pi)
