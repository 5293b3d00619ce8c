"""Mutant: the denominator is dG + nG nH (dG not multiplied by dH); right only when dH = 1."""
MUTATES = "closed_loop_tf"
import control
import numpy as np


def closed_loop_tf(num_G, den_G, num_H, den_H):
    num = np.polymul(num_G, den_H)
    den = np.polyadd(den_G, np.polymul(num_G, num_H))
    return control.tf(num, den)
