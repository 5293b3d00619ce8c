"""Mutant: zeta < 1 called overdamped and zeta > 1 underdamped."""
MUTATES = "classify_damping"
import math


def classify_damping(A, J, B):
    K, a = A / J, B / J
    zeta = a / (2.0 * math.sqrt(K))
    if abs(zeta - 1.0) <= 1e-6:
        return "critically damped"
    return "overdamped" if zeta < 1.0 else "underdamped"
