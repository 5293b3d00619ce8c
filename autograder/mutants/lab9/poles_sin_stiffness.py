"""Mutant: linearised stiffness mgl sin r instead of mgl cos r."""
MUTATES = "closed_loop_poles"
import math

import numpy as np


def closed_loop_poles(arm, r, gains):
    k = arm["mgl"] * math.sin(r)
    Kp, Ki, Kd, Tf = gains["Kp"], gains["Ki"], gains["Kd"], gains["Tf"]
    plant = [arm["J"], arm["B"], k]
    filt = [Tf, 1.0]
    poly = np.polymul(np.polymul(plant, [1.0, 0.0]), filt)
    poly = np.polyadd(poly, np.polymul([Kp, 0.0], filt))
    poly = np.polyadd(poly, np.polymul([Ki], filt))
    poly = np.polyadd(poly, [Kd, 0.0, 0.0])
    poly = np.trim_zeros(np.asarray(poly, dtype=float), "f")
    return np.roots(poly)
