"""Linear-system helpers shared by the joint models: gain rows, closed loop ``A - B K``, LQR, Riccati, propagation.
"""
from __future__ import annotations

import control as ct
import numpy as np
import scipy.linalg

#: Private helpers, except the stability-window search that :mod:`course.models.observer` exports.
__all__: list[str] = []


def _as_gain_row(K, n):
    K = np.asarray(K, dtype=float).reshape(-1)
    if K.shape != (n,):
        raise ValueError(f"expected {n} state-feedback gains, got an array of shape {np.shape(K)}")
    return K


def _propagate(A, x0, t):
    """Exact solution of x' = A x at the times t (matrix exponential; one expm per distinct step)."""
    t = np.asarray(t, dtype=float).reshape(-1)
    out = np.empty((t.size, x0.size))
    out[0] = scipy.linalg.expm(A * t[0]) @ x0
    steps = np.diff(t)
    uniform = steps.size and np.allclose(steps, steps[0], rtol=1e-9, atol=0.0)
    phi = scipy.linalg.expm(A * steps[0]) if uniform else None
    for i in range(1, t.size):
        out[i] = phi @ out[i - 1] if uniform else scipy.linalg.expm(A * t[i]) @ x0
    return out


def _closed_loop_matrix(A, B, K):
    # Shared by both plants: A - B K for a gain row of the plant's order (u = -K x).
    return A - B @ _as_gain_row(K, A.shape[0])[None, :]


def _lqr_row(A, B, Q, R):
    K, _, _ = ct.lqr(A, B, np.asarray(Q, dtype=float), np.atleast_2d(float(np.squeeze(R))))
    return np.asarray(K, dtype=float).reshape(-1)


def _riccati(A, B, Q, R):
    return scipy.linalg.solve_continuous_are(A, B, np.asarray(Q, dtype=float), np.atleast_2d(float(np.squeeze(R))))


def stable_interval(is_stable, value, bounds, rtol=1e-9):
    """The connected interval around ``value`` on which ``is_stable`` holds, found by doubling steps and bisection.

    One search for every stability window of the models:
    :meth:`course.models.flexible_joint.FlexibleJoint.stable_interval` (a plant parameter under state
    feedback) and :mod:`course.models.observer` (the eight poles of plant and observer as the real
    stiffness changes) both use it.

    Parameters
    ----------
    is_stable : callable
        ``is_stable(v) -> bool``.
    value : float
        Where the search starts (must be stable).
    bounds : (float, float)
        Search no further than these values.
    rtol : float, optional
        Resolution of the edges, relative to ``value``.

    Returns
    -------
    (float, float) or None
        The edges (an edge equals a bound when it is still stable there), or None when ``value`` is unstable.

    Examples
    --------
    >>> lo, hi = stable_interval(lambda v: v * v < 4.0, 1.0, (-10.0, 10.0), rtol=1e-6)
    >>> round(lo, 4), round(hi, 4)
    (-2.0, 2.0)
    """
    lo_bound, hi_bound = bounds
    if not lo_bound < value < hi_bound:
        raise ValueError(f"bounds {bounds} must contain {value}")
    scale = abs(value) if value else 1.0

    def bisect(good, bad):
        while abs(bad - good) > rtol * scale:
            mid = 0.5 * (good + bad)
            good, bad = (mid, bad) if is_stable(mid) else (good, mid)
        return good

    def edge(direction, limit):
        last, step = value, rtol * scale
        while True:
            v = value + direction * step
            if direction * (v - limit) >= 0:
                return float(limit) if is_stable(limit) else bisect(last, limit)
            if not is_stable(v):
                return bisect(last, v)
            last, step = v, 2.0 * step

    if not is_stable(value):
        return None
    return edge(-1.0, lo_bound), edge(+1.0, hi_bound)
