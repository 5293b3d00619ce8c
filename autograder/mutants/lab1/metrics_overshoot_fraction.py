"""Mutant: overshoot as a fraction, not in percent."""
MUTATES = "step_metrics"
import numpy as np


def step_metrics(t, y):
    t, y = np.asarray(t, dtype=float), np.asarray(y, dtype=float)
    final = y[-1]
    rise = t[np.flatnonzero(y >= 0.9 * final)[0]] - t[np.flatnonzero(y >= 0.1 * final)[0]]
    overshoot = max(0.0, (y.max() - final) / final)
    outside = np.flatnonzero(np.abs(y - final) > 0.02 * final)
    settling = t[outside[-1] + 1] if outside.size else t[0]
    return {"rise_time": float(rise), "overshoot": float(overshoot), "settling_time": float(settling)}
