"""Mutant: np.unwrap along time, which removes jumps but not a constant offset of 2 pi."""
MUTATES = "error_traces"

import numpy as np


def error_traces(time, reference, actual, t_start, t_contact):
    time, reference, actual = np.asarray(time), np.asarray(reference), np.asarray(actual)
    keep = (time >= t_start - 1e-12) & (time <= t_contact + 1e-12)
    error = np.unwrap(reference[keep] - actual[keep], axis=0)
    return {"time": time[keep] - t_start, "error": error}
