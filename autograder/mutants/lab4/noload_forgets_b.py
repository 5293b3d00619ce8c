"""Mutant: the rotor friction is forgotten, so the no-load speed is V / Kb."""
MUTATES = "no_load_speed"


def no_load_speed(V, R, Kt, B):
    return V / Kt
