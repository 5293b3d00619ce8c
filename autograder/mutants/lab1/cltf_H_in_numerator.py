"""Mutant: the numerator is the loop transfer GH instead of G."""
MUTATES = "closed_loop_tf"
import control
import numpy as np


def closed_loop_tf(num_G, den_G, num_H, den_H):
    num = np.polymul(num_G, num_H)
    den = np.polyadd(np.polymul(den_G, den_H), np.polymul(num_G, num_H))
    return control.tf(num, den)
