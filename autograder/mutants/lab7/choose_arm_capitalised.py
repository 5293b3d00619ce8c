"""Mutant: the arm's name is returned capitalised ("Left"), which is not one of the two names."""
MUTATES = "choose_arm"


def choose_arm(x, y):
    return "Left" if y >= 0 else "Right"
