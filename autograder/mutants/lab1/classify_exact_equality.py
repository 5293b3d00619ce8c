"""Mutant: critical damping only when zeta == 1.0 exactly (no tolerance)."""
MUTATES = "classify_damping"
import math


def classify_damping(A, J, B):
    K, a = A / J, B / J
    zeta = a / (2.0 * math.sqrt(K))
    if zeta == 1.0:
        return "critically damped"
    return "underdamped" if zeta < 1.0 else "overdamped"
