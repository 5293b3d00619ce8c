"""Mutant: the wrong arm (left and right swapped)."""
MUTATES = "choose_arm"


def choose_arm(x, y):
    return "right" if y >= 0 else "left"
