"""Mutant: the errors are not wrapped, so a joint one turn further looks 2 pi away."""
MUTATES = "error_traces"

import numpy as np


def error_traces(time, reference, actual, t_start, t_contact):
    time, reference, actual = np.asarray(time), np.asarray(reference), np.asarray(actual)
    keep = (time >= t_start - 1e-12) & (time <= t_contact + 1e-12)
    return {"time": time[keep] - t_start, "error": reference[keep] - actual[keep]}
