"""Padé models of the delay: the rational approximation, its closed loop, its error, the order a tolerance needs.
"""
from __future__ import annotations

import functools

import numpy as np
import control as ct

from course.models.latency.response import open_loop
from course.models.latency.roots import delay_roots, pade_roots

__all__ = [
    "pade_delay",
    "pade_closed_loop",
    "pade_error",
    "pade_order_for_accuracy",
]


def pade_delay(t0, order):
    """Return the Padé approximation of ``exp(-s t0)`` of the given order as a ``control.TransferFunction``.

    Parameters
    ----------
    t0 : float
        Delay [s].
    order : int
        Degree of numerator and denominator (``control.pade``).

    Returns
    -------
    control.TransferFunction

    Examples
    --------
    >>> P = pade_delay(1.0, 2)
    >>> bool(abs(abs(P(1j)) - 1.0) < 1e-12)     # all-pass: unit magnitude at every frequency
    True
    """
    num, den = ct.pade(float(t0), int(order))
    return ct.tf(num, den)


def pade_closed_loop(a, K, t0, order):
    """Return the closed loop ``G P / (1 + G P)`` with ``G = K/(s(s+a))`` and ``P`` the Padé delay.

    Parameters
    ----------
    a, K, t0 : float
        As in :func:`delay_characteristic`.
    order : int
        Padé order.

    Returns
    -------
    control.TransferFunction
        ``order + 2`` poles.

    Examples
    --------
    >>> pade_closed_loop(2.0, 0.5, 1.0, 3).poles().size
    5
    """
    return ct.feedback(open_loop(a, K) * pade_delay(t0, order), 1)


def pade_error(t0, order, omega):
    """Return ``|exp(-j w t0) - P(j w)|`` on a frequency grid: how far the Padé model is from the delay.

    Both have unit magnitude; the error is the phase mismatch ``2 |sin(dphi/2)|``.

    Parameters
    ----------
    t0 : float
    order : int
    omega : array_like
        Frequencies [rad/s].

    Returns
    -------
    ndarray of float

    Examples
    --------
    >>> e = pade_error(1.0, 3, [0.1, 1.0, 10.0])
    >>> bool(e[0] < 1e-8 and e[2] > 0.5)
    True
    """
    omega = np.asarray(omega, dtype=float)
    num, den = ct.pade(float(t0), int(order))
    jw = 1j * omega
    approx = np.polyval(num, jw) / np.polyval(den, jw)
    return np.abs(np.exp(-jw * t0) - approx)


@functools.lru_cache(maxsize=64)
def _rightmost_root(a, K, t0):
    """The rightmost root of the delayed loop, kept: orders for several tolerances share it."""
    return complex(delay_roots(a, K, t0, n=1)[0])


def pade_order_for_accuracy(a, K, t0, tol, max_order=20):
    """Return the smallest Padé order whose rightmost closed-loop root is within ``tol`` of the true one.

    Parameters
    ----------
    a, K, t0 : float
    tol : float
        Allowed distance ``|s_pade - s_true|`` between the rightmost roots [1/s].
    max_order : int, optional

    Returns
    -------
    int

    Examples
    --------
    >>> pade_order_for_accuracy(2.0, 0.5, 0.0, 1e-9)
    1
    """
    true = _rightmost_root(float(a), float(K), float(t0))
    for order in range(1, int(max_order) + 1):
        approx = pade_roots(a, K, t0, order)
        # The Padé root nearest to the true rightmost one (the model may add spurious roots).
        if np.min(np.abs(approx - true)) <= tol:
            return order
    raise RuntimeError(f"no Padé order up to {max_order} reaches tol={tol} for a={a}, K={K}, t0={t0}")
