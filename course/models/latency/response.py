"""The delayed loop in time and frequency: its step response, the open loop ``K/(s(s+a))``, its frequency response.
"""
from __future__ import annotations

import numpy as np
import control as ct

from course.models.latency.roots import _check_loop
from course.models.timeresp import TimeResponse

__all__ = [
    "delayed_step_response",
    "open_loop",
    "delayed_open_loop_frd",
]


def delayed_step_response(a, K, t0, t_end, dt=0.01, r=1.0):
    """Integrate the delayed loop ``x'' + a x' = K e(t - t0)``, ``e = r - x``, after a step of ``r`` at ``t = 0``.

    The arm starts at rest. Fourth-order Runge-Kutta with a fixed step; the delayed error between
    stored samples comes from cubic Hermite interpolation of ``x`` and ``x'``, so the scheme keeps
    fourth-order accuracy. The step is shortened so that a whole number of steps spans ``t0``;
    the time grid ends at the first step at or after ``t_end``.

    Parameters
    ----------
    a, K : float
        As in :func:`delay_characteristic`.
    t0 : float
        Delay [s], ``>= 0``.
    t_end : float
        Duration [s].
    dt : float, optional
        Largest integration step [s].
    r : float, optional
        Height of the reference step [rad].

    Returns
    -------
    TimeResponse
        Unpacks as ``t, y``: times [s] and arm angle [rad]; ``x`` holds the states (angle [rad],
        rate [rad/s]) as columns.

    Examples
    --------
    >>> t, x = delayed_step_response(2.0, 0.5, 1.0, 2.0)
    >>> bool(np.all(x[t <= 1.0 + 1e-12] == 0.0) and x[-1] > 0.0)   # nothing moves before the delay has passed
    True
    """
    a, K, t0 = _check_loop(a, K, t0)
    if t0 > 0:
        # A whole number of steps per delay puts the delayed reference jump on a step boundary.
        dt = t0 / np.ceil(t0 / float(dt))
    steps = int(np.ceil(float(t_end) / dt - 1e-9))
    t = np.arange(steps + 1) * dt
    x = np.zeros(steps + 1)
    v = np.zeros(steps + 1)

    def delayed_error(tq, left):
        # The delayed reference jumps at tq = 0; a stage ending a step there takes the value before the jump.
        if tq < -1e-9 * dt or (left and tq <= 1e-9 * dt):
            return 0.0                      # the reference step has not happened yet, the arm is at rest
        tq = max(tq, 0.0)
        k = min(int(tq / dt), steps - 1)
        h = tq / dt - k
        h00, h10, h01, h11 = 2*h**3 - 3*h**2 + 1, h**3 - 2*h**2 + h, -2*h**3 + 3*h**2, h**3 - h**2
        xq = h00 * x[k] + h10 * dt * v[k] + h01 * x[k + 1] + h11 * dt * v[k + 1]
        return r - xq

    def accel(tq, xq, vq, left=False):
        e = (r - xq) if t0 == 0.0 else delayed_error(tq - t0, left)
        return K * e - a * vq

    for i in range(steps):
        ti, xi, vi = t[i], x[i], v[i]
        k1x, k1v = vi, accel(ti, xi, vi)
        k2x, k2v = vi + 0.5 * dt * k1v, accel(ti + 0.5 * dt, xi + 0.5 * dt * k1x, vi + 0.5 * dt * k1v)
        k3x, k3v = vi + 0.5 * dt * k2v, accel(ti + 0.5 * dt, xi + 0.5 * dt * k2x, vi + 0.5 * dt * k2v)
        k4x, k4v = vi + dt * k3v, accel(ti + dt, xi + dt * k3x, vi + dt * k3v, left=True)
        x[i + 1] = xi + dt / 6.0 * (k1x + 2 * k2x + 2 * k3x + k4x)
        v[i + 1] = vi + dt / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v)
    return TimeResponse(t, x, x=np.column_stack([x, v]))


def open_loop(a, K):
    """Return the undelayed open loop ``K / (s (s + a))`` as a ``control.TransferFunction``.

    Parameters
    ----------
    a : float
        ``B/J`` [1/s].
    K : float
        ``A/J`` [1/s^2].

    Returns
    -------
    control.TransferFunction
        Continuous time.

    Examples
    --------
    >>> open_loop(2.0, 0.5).poles().real.tolist()
    [-2.0, 0.0]
    """
    return ct.tf([float(K)], [1.0, float(a), 0.0])


def delayed_open_loop_frd(a, K, t0, omega):
    """Return the exact frequency response of ``K e^{-j w t0} / (j w (j w + a))`` as a ``control.FRD``.

    python-control has no exact delay element; on a frequency grid the delay is the factor
    ``exp(-j w t0)``, so margins of the true delayed loop can be read with ``control.margin``.

    Parameters
    ----------
    a, K, t0 : float
    omega : array_like
        Frequencies [rad/s], positive and increasing.

    Returns
    -------
    control.FrequencyResponseData

    Examples
    --------
    >>> w = np.logspace(-2, 1, 200)
    >>> gm, pm, wg, wp = ct.margin(delayed_open_loop_frd(2.0, 0.5, 0.0, w))
    >>> bool(abs(pm - 82.9) < 0.1)
    True
    """
    omega = np.asarray(omega, dtype=float)
    jw = 1j * omega
    response = K * np.exp(-jw * t0) / (jw * (jw + a))
    return ct.frd(response, omega)
