"""Alternative: crossing times from the nearest samples (no interpolation), which the lab allows."""
ALTERNATIVE = "step_metrics"
import numpy as np


def step_metrics(t, y):
    t, y = np.asarray(t, dtype=float), np.asarray(y, dtype=float)
    final = y[-1]
    rise = t[np.argmax(y >= 0.9 * final)] - t[np.argmax(y >= 0.1 * final)]
    overshoot = max(0.0, (y.max() / final - 1.0) * 100.0)
    inside = np.abs(y - final) <= 0.02 * final
    outside = np.flatnonzero(~inside)
    settling = t[0] if outside.size == 0 else t[outside[-1] + 1]
    return dict(rise_time=rise, overshoot=overshoot, settling_time=settling)
