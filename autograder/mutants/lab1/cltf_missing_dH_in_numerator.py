"""Mutant: the numerator keeps nG but drops the factor dH."""
MUTATES = "closed_loop_tf"
import control
import numpy as np


def closed_loop_tf(num_G, den_G, num_H, den_H):
    den = np.polyadd(np.polymul(den_G, den_H), np.polymul(num_G, num_H))
    return control.tf(num_G, den)
