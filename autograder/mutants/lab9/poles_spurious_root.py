"""Mutant: keeps the leading zero when Tf = 0 (a spurious root)."""
MUTATES = "closed_loop_poles"
import math

import numpy as np


def closed_loop_poles(arm, r, gains):
    k = arm["mgl"] * math.cos(r)
    Kp, Ki, Kd, Tf = gains["Kp"], gains["Ki"], gains["Kd"], gains["Tf"]
    plant = [arm["J"], arm["B"], k]
    filt = [Tf, 1.0]
    poly = np.polymul(np.polymul(plant, [1.0, 0.0]), filt)
    poly = np.polyadd(poly, np.polymul([Kp, 0.0], filt))
    poly = np.polyadd(poly, np.polymul([Ki], filt))
    poly = np.polyadd(poly, [Kd, 0.0, 0.0])
    poly = np.asarray(poly, dtype=float)
    poly[0] = poly[0] if poly[0] else 1e-12
    return np.roots(poly)
