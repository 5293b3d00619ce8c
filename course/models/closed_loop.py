"""Closed-loop transfer functions of a single feedback loop: C/R = G/(1 + GH).

A forward path ``G`` turns the error ``E = R - B`` into the controlled variable ``C``; a feedback
path ``H`` turns ``C`` into the signal ``B`` that is compared with the reference ``R``. Eliminating
``E`` and ``B`` leaves ``C/R = G/(1 + GH)``; the numerator of ``1 + GH`` is the characteristic
polynomial whose roots (the closed-loop poles) decide stability.

Every function accepts a SISO :class:`control.TransferFunction`, a ``(num, den)`` pair of
coefficient sequences (highest power of ``s`` first) or a plain number.
"""
from __future__ import annotations

import numbers

import control
import numpy as np

__all__ = [
    "closed_loop",
    "error_transfer",
    "characteristic_polynomial",
    "closed_loop_poles",
    "is_stable",
]


def _trim(coeffs):
    """Drop leading zeros (keep at least one coefficient) so degrees are honest."""
    c = np.atleast_1d(np.asarray(coeffs, dtype=float))
    if c.ndim != 1:
        raise ValueError(f"expected a 1-D sequence of polynomial coefficients, got shape {c.shape}")
    nonzero = np.flatnonzero(c)
    return c[nonzero[0]:] if nonzero.size else np.zeros(1)


def _num_den(system, name="system"):
    """Return (num, den) coefficient arrays of a SISO system given in any accepted form."""
    if isinstance(system, control.TransferFunction):
        if system.ninputs != 1 or system.noutputs != 1:
            raise ValueError(f"{name} must be SISO, got {system.noutputs} outputs x {system.ninputs} inputs")
        num, den = system.num[0][0], system.den[0][0]
    elif isinstance(system, control.StateSpace):
        return _num_den(control.ss2tf(system), name)
    elif isinstance(system, numbers.Number) and not isinstance(system, bool):
        if isinstance(system, complex):
            raise TypeError(f"{name} must be real, got {system!r}")
        num, den = [float(system)], [1.0]
    elif isinstance(system, (tuple, list)) and len(system) == 2:
        num, den = system
    else:
        raise TypeError(f"{name} must be a control.TransferFunction, a (num, den) pair or a number; "
                        f"got {type(system).__name__}")
    num, den = _trim(num), _trim(den)
    if not np.any(den):
        raise ZeroDivisionError(f"{name} has a zero denominator")
    return num, den


def _sign_factor(positive):
    # Negative feedback subtracts B from R (E = R - B); positive feedback adds it.
    return 1.0 if positive else -1.0


def characteristic_polynomial(G, H=1, positive=False):
    """Return the characteristic polynomial of the loop, coefficients highest power first.

    With ``G = nG/dG`` and ``H = nH/dH`` the polynomial is ``dG dH + nG nH`` for negative
    feedback (the numerator of ``1 + GH``) and ``dG dH - nG nH`` for positive feedback. No
    common factors are cancelled: a cancelled pole is still a mode of the loop.

    Parameters
    ----------
    G, H : control.TransferFunction, (num, den) or float
        Forward and feedback paths; ``H`` defaults to unity feedback.
    positive : bool, optional
        Positive feedback (``E = R + B``) instead of the usual negative feedback.

    Returns
    -------
    numpy.ndarray
        Coefficients, highest power of ``s`` first, leading zeros removed.

    Examples
    --------
    The arm of the notes with K = 1, a = 2, G = K/(s(s + a)):

    >>> characteristic_polynomial(([1], [1, 2, 0])).tolist()
    [1.0, 2.0, 1.0]
    >>> characteristic_polynomial(([1], [1, 2, 0]), positive=True).tolist()
    [1.0, 2.0, -1.0]
    """
    nG, dG = _num_den(G, "G")
    nH, dH = _num_den(H, "H")
    return _trim(np.polyadd(np.polymul(dG, dH), -_sign_factor(positive) * np.polymul(nG, nH)))


def closed_loop(G, H=1, positive=False):
    """Return the closed-loop transfer function ``C/R = G/(1 + GH)``.

    Written over polynomials: ``C/R = nG dH / (dG dH + nG nH)`` (``-`` for positive feedback,
    where ``C/R = G/(1 - GH)``). The same as ``control.feedback(G, H, sign)``.

    Parameters
    ----------
    G, H : control.TransferFunction, (num, den) or float
        Forward and feedback paths; ``H`` defaults to unity feedback.
    positive : bool, optional
        Positive feedback instead of negative feedback.

    Returns
    -------
    control.TransferFunction

    Examples
    --------
    >>> T = closed_loop(([1], [1, 2, 0]))
    >>> T.num[0][0].tolist(), T.den[0][0].tolist()
    ([1.0], [1.0, 2.0, 1.0])
    >>> float(control.dcgain(T))
    1.0
    """
    nG, _ = _num_den(G, "G")
    _, dH = _num_den(H, "H")
    return control.tf(_trim(np.polymul(nG, dH)), characteristic_polynomial(G, H, positive))


def error_transfer(G, H=1, positive=False):
    """Return ``E/R = 1/(1 + GH)``, the transfer function from reference to error.

    Parameters
    ----------
    G, H : control.TransferFunction, (num, den) or float
    positive : bool, optional
        Positive feedback instead of negative feedback.

    Returns
    -------
    control.TransferFunction

    Examples
    --------
    A type-1 loop (an integrator in G) follows a step with no error:

    >>> float(control.dcgain(error_transfer(([1], [1, 2, 0]))))
    0.0
    """
    _, dG = _num_den(G, "G")
    _, dH = _num_den(H, "H")
    return control.tf(_trim(np.polymul(dG, dH)), characteristic_polynomial(G, H, positive))


def closed_loop_poles(G, H=1, positive=False):
    """Return the roots of the characteristic polynomial, rightmost first.

    Parameters
    ----------
    G, H : control.TransferFunction, (num, den) or float
    positive : bool, optional
        Positive feedback instead of negative feedback.

    Returns
    -------
    numpy.ndarray of complex
        Sorted by decreasing real part, then by decreasing imaginary part.

    Examples
    --------
    >>> closed_loop_poles(([1], [1, 2, 0])).real.round(6).tolist()
    [-1.0, -1.0]
    """
    roots = np.roots(characteristic_polynomial(G, H, positive)).astype(complex)
    order = np.lexsort((-roots.imag, -roots.real))
    return roots[order]


def is_stable(G, H=1, positive=False, tol=1e-9):
    """Return True when every closed-loop pole lies strictly in the left half-plane.

    Parameters
    ----------
    G, H : control.TransferFunction, (num, den) or float
    positive : bool, optional
        Positive feedback instead of negative feedback.
    tol : float, optional
        A pole with real part above ``-tol`` counts as not stable (poles on the imaginary axis
        give a marginally stable, not a stable, loop).

    Returns
    -------
    bool

    Examples
    --------
    >>> is_stable(([1], [1, 2, 0])), is_stable(([1], [1, 2, 0]), positive=True)
    (True, False)
    """
    return bool(np.all(closed_loop_poles(G, H, positive).real < -tol))
