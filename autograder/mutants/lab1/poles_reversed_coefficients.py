"""Mutant: passes the coefficients to np.roots lowest power first."""
MUTATES = "closed_loop_poles"
import numpy as np


def closed_loop_poles(num_G, den_G, num_H, den_H):
    characteristic = np.polyadd(np.polymul(den_G, den_H), np.polymul(num_G, num_H))
    poles = np.roots(characteristic[::-1]).astype(complex)
    return poles[np.argsort(-poles.real, kind="stable")]
