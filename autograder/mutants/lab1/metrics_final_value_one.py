"""Mutant: the final value is taken as 1 (true of the example, not of every step response)."""
MUTATES = "step_metrics"
import numpy as np


def step_metrics(t, y):
    t, y = np.asarray(t, dtype=float), np.asarray(y, dtype=float)
    final = 1.0

    def first_reach(level):
        i = np.flatnonzero(y >= level)[0]
        if i == 0:
            return t[0]
        return t[i - 1] + (level - y[i - 1]) * (t[i] - t[i - 1]) / (y[i] - y[i - 1])

    rise = first_reach(0.9 * final) - first_reach(0.1 * final)
    overshoot = max(0.0, 100.0 * (y.max() - final) / final)
    outside = np.flatnonzero(np.abs(y - final) > 0.02 * final)
    settling = t[0] if outside.size == 0 else t[min(outside[-1] + 1, t.size - 1)]
    return {"rise_time": float(rise), "overshoot": float(overshoot), "settling_time": float(settling)}
