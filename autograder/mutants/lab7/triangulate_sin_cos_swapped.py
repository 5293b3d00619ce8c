"""Mutant: sine and cosine swapped when the point is built from the distance along the left ray."""
MUTATES = "triangulate"

import math


def triangulate(gamma_left, gamma_right):
    b = 0.08
    lam = 2 * b * math.cos(gamma_right) / math.sin(gamma_right - gamma_left)
    return (lam * math.sin(gamma_left), b + lam * math.cos(gamma_left))
