"""Mutant: the left eye is put on the -y side (left and right swapped)."""
MUTATES = "triangulate"

import math


def triangulate(gamma_left, gamma_right):
    b = -0.08
    lam = 2 * b * math.cos(gamma_right) / math.sin(gamma_right - gamma_left)
    return (lam * math.cos(gamma_left), b + lam * math.sin(gamma_left))
