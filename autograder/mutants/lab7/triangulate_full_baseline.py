"""Mutant: the eyes are placed 0.08 m from each other instead of 0.08 m from the middle."""
MUTATES = "triangulate"

import math


def triangulate(gamma_left, gamma_right):
    b = 0.04
    lam = 2 * b * math.cos(gamma_right) / math.sin(gamma_right - gamma_left)
    return (lam * math.cos(gamma_left), b + lam * math.sin(gamma_left))
