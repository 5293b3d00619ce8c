"""Mutant: the error taken as actual - reference."""
MUTATES = "error_traces"

import numpy as np


def error_traces(time, reference, actual, t_start, t_contact):
    time, reference, actual = np.asarray(time), np.asarray(reference), np.asarray(actual)
    keep = (time >= t_start - 1e-12) & (time <= t_contact + 1e-12)
    error = (actual[keep] - reference[keep] + np.pi) % (2 * np.pi) - np.pi
    return {"time": time[keep] - t_start, "error": error}
