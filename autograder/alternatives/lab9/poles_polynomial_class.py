"""Alternative: numpy.polynomial.Polynomial (lowest power first) and its roots(), returned as a list of complex."""
ALTERNATIVE = "closed_loop_poles"
import math

from numpy.polynomial import Polynomial as P


def closed_loop_poles(arm, r, gains):
    s = P([0.0, 1.0])
    plant = arm["J"] * s**2 + arm["B"] * s + arm["mgl"] * math.cos(r)
    filt = gains["Tf"] * s + 1.0
    char = plant * s * filt + gains["Kp"] * s * filt + gains["Ki"] * filt + gains["Kd"] * s**2
    char = char.trim()
    return [complex(p) for p in char.roots()]
