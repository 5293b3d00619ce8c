"""Alternative: zeta = B / (2 J wn) with wn = sqrt(A/J), and (K, a) returned as a list."""
ALTERNATIVE = ("arm_constants", "classify_damping")
import numpy as np


def arm_constants(A, J, B):
    return [A / J, B / J]


def classify_damping(A, J, B):
    wn = np.sqrt(A / J)
    zeta = B / (2.0 * J * wn)
    if np.isclose(zeta, 1.0, rtol=0.0, atol=1e-6):
        return "critically damped"
    return "overdamped" if zeta > 1 else "underdamped"
