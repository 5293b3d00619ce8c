"""Mutant: `time < t_contact` drops the sample at the touch (the text says up to and including)."""
MUTATES = "error_traces"

import numpy as np


def error_traces(time, reference, actual, t_start, t_contact):
    time, reference, actual = np.asarray(time), np.asarray(reference), np.asarray(actual)
    keep = (time >= t_start) & (time < t_contact)
    error = (reference[keep] - actual[keep] + np.pi) % (2 * np.pi) - np.pi
    return {"time": time[keep] - t_start, "error": error}
