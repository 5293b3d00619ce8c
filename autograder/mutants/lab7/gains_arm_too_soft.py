"""Mutant: arm gains so soft that the hand does not get to the ball in time."""
MUTATES = "controller_gains"


def controller_gains():
    return {"eye": (0.072, 0.00384), "arm": (0.02, 0.2)}
