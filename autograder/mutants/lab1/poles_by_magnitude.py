"""Mutant: the poles are sorted by magnitude (smallest first) instead of by decreasing real part."""
MUTATES = "closed_loop_poles"
import numpy as np


def closed_loop_poles(num_G, den_G, num_H, den_H):
    characteristic = np.polyadd(np.polymul(den_G, den_H), np.polymul(num_G, num_H))
    poles = np.roots(characteristic).astype(complex)
    return poles[np.argsort(np.abs(poles), kind="stable")]
