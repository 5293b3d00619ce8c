"""Mutant: time kept from the start of the run, not from placing the ball."""
MUTATES = "error_traces"

import numpy as np


def error_traces(time, reference, actual, t_start, t_contact):
    time, reference, actual = np.asarray(time), np.asarray(reference), np.asarray(actual)
    keep = (time >= t_start - 1e-12) & (time <= t_contact + 1e-12)
    error = (reference[keep] - actual[keep] + np.pi) % (2 * np.pi) - np.pi
    return {"time": time[keep], "error": error}
