"""Mutant: friction is taken as helping the motor, Kt V / (Kt^2 - R B)."""
MUTATES = "no_load_speed"


def no_load_speed(V, R, Kt, B):
    return Kt * V / (Kt * Kt - R * B)
