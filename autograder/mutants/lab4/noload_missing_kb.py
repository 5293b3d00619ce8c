"""Mutant: the back-emf term loses its Kb, Kt V / (R B + Kt)."""
MUTATES = "no_load_speed"


def no_load_speed(V, R, Kt, B):
    return Kt * V / (R * B + Kt)
