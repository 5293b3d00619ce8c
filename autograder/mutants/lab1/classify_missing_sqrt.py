"""Mutant: zeta = a / (2 K), the square root of K forgotten."""
MUTATES = "classify_damping"


def classify_damping(A, J, B):
    K, a = A / J, B / J
    zeta = a / (2.0 * K)
    if abs(zeta - 1.0) <= 1e-6:
        return "critically damped"
    return "underdamped" if zeta < 1.0 else "overdamped"
