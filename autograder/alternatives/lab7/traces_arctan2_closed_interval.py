"""Alternative: the wrap by arctan2(sin, cos), which gives +pi (not -pi) for an error of exactly pi."""
ALTERNATIVE = "error_traces"

import numpy as np


def error_traces(time, reference, actual, t_start, t_contact):
    time = np.asarray(time, dtype=float)
    lo, hi = np.searchsorted(time, t_start, side="left"), np.searchsorted(time, t_contact, side="right")
    e = np.asarray(reference)[lo:hi] - np.asarray(actual)[lo:hi]
    return {"time": list(time[lo:hi] - t_start), "error": np.arctan2(np.sin(e), np.cos(e))}
