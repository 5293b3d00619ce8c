"""Mutant: the "critical" case uses kd = 2 kp (not 2 sqrt(kp)), which is not critical damping."""
MUTATES = "damping_cases"


def damping_cases():
    wn = 6.0
    return {"under": (wn ** 2, 0.8 * wn), "critical": (wn ** 2, 2 * wn ** 2), "over": (wn ** 2, 3.2 * wn)}
