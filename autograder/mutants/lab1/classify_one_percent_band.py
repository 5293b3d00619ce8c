"""Mutant: anything within 1 % of zeta = 1 is called critically damped (the lab asks for 1e-6)."""
MUTATES = "classify_damping"
import math


def classify_damping(A, J, B):
    zeta = (B / J) / (2.0 * math.sqrt(A / J))
    if abs(zeta - 1.0) <= 1e-2:
        return "critically damped"
    return "underdamped" if zeta < 1.0 else "overdamped"
