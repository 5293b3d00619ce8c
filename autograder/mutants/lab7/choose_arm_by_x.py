"""Mutant: the arm is chosen by the sign of x (ahead or behind) instead of y."""
MUTATES = "choose_arm"


def choose_arm(x, y):
    return "left" if x >= 0 else "right"
