"""Mutant: natural frequency of 40 rad/s, beyond what the motors' torque-speed lines allow."""
MUTATES = "damping_cases"


def damping_cases():
    wn = 40.0
    return {"under": (wn ** 2, 0.8 * wn), "critical": (wn ** 2, 2 * wn), "over": (wn ** 2, 3.2 * wn)}
