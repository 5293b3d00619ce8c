"""Mutant: a hard-coded 1 cm dead band around y = 0 that picks the right arm for small positive y."""
MUTATES = "choose_arm"


def choose_arm(x, y):
    return "left" if y > 0.01 else "right"
