"""Mutant: returns the open-loop poles (roots of dG) instead of the closed-loop ones."""
MUTATES = "closed_loop_poles"
import numpy as np


def closed_loop_poles(num_G, den_G, num_H, den_H):
    poles = np.roots(np.polymul(den_G, den_H)).astype(complex)
    return poles[np.argsort(-poles.real, kind="stable")]
