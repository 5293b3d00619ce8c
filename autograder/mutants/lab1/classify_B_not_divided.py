"""Mutant: uses B instead of a = B/J in the damping ratio."""
MUTATES = "classify_damping"
import math


def classify_damping(A, J, B):
    K = A / J
    zeta = B / (2.0 * math.sqrt(K))
    if abs(zeta - 1.0) <= 1e-6:
        return "critically damped"
    return "underdamped" if zeta < 1.0 else "overdamped"
