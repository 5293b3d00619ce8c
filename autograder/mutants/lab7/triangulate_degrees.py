"""Mutant: treats the eye angles as degrees (math.radians on angles already in rad)."""
MUTATES = "triangulate"

import math


def triangulate(gamma_left, gamma_right):
    b = 0.08
    gl, gr = math.radians(gamma_left), math.radians(gamma_right)
    lam = 2 * b * math.cos(gr) / math.sin(gr - gl)
    return (lam * math.cos(gl), b + lam * math.sin(gl))
