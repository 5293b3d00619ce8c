"""Mutant: eye gains sized for the arm's inertia: far too stiff for the light eye at 200 Hz."""
MUTATES = "controller_gains"


def controller_gains():
    return {"eye": (40.0, 4.0), "arm": (40.0, 4.0)}
