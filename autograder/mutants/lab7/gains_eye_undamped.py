"""Mutant: almost no damping on the eyes, so they ring around the ball and never settle."""
MUTATES = "controller_gains"


def controller_gains():
    return {"eye": (0.072, 1e-5), "arm": (40.0, 4.0)}
