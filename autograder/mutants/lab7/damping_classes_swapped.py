"""Mutant: the under- and over-damped gains are swapped."""
MUTATES = "damping_cases"


def damping_cases():
    wn = 6.0
    return {"under": (wn ** 2, 3.2 * wn), "critical": (wn ** 2, 2 * wn), "over": (wn ** 2, 0.8 * wn)}
