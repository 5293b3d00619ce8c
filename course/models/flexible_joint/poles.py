"""Target poles of pole placement (two damped oscillators), their sorting, and the thesis's gain sign.
"""
from __future__ import annotations

import numpy as np

__all__ = [
    "sort_poles",
    "thesis_alpha",
    "two_oscillator_coefficients",
    "two_oscillator_poles",
]


def sort_poles(poles):
    """Return poles sorted by real part, then imaginary part (a stable order for tables and tests).

    Parameters
    ----------
    poles : array_like of complex

    Returns
    -------
    numpy.ndarray of complex

    Examples
    --------
    >>> sort_poles([-1 + 1j, -3, -1 - 1j])
    array([-3.+0.j, -1.-1.j, -1.+1.j])
    """
    p = np.asarray(poles, dtype=complex).reshape(-1)
    return p[np.lexsort((p.imag, p.real))]


def thesis_alpha(K):
    """Convert kit gains (``u = -K x``) into the thesis's gains ``alpha`` (closed loop ``A + B alpha``).

    Parameters
    ----------
    K : array_like
        Gains in the kit's convention.

    Returns
    -------
    numpy.ndarray
        ``-K`` as a flat array.

    Examples
    --------
    >>> thesis_alpha([1.0, -2.0])
    array([-1.,  2.])
    """
    return -np.asarray(K, dtype=float).reshape(-1)


def two_oscillator_coefficients(omega1, omega2, xi1, xi2):
    """Coefficients of ``(s^2 + 2 xi1 omega1 s + omega1^2)(s^2 + 2 xi2 omega2 s + omega2^2)``.

    Parameters
    ----------
    omega1, omega2 : float
        Undamped natural frequencies of the two target oscillators [rad/s].
    xi1, xi2 : float
        Their damping ratios.

    Returns
    -------
    numpy.ndarray
        ``[c0, c1, c2, c3]``, the coefficients of ``s^0 ... s^3`` of the monic quartic
        (ascending powers, the order the thesis uses in eqs. 12.12 and 12.14).

    Examples
    --------
    >>> two_oscillator_coefficients(1.0, 2.0, 0.5, 0.25)
    array([4., 5., 6., 2.])
    """
    quartic = np.polymul([1.0, 2.0 * xi1 * omega1, omega1 ** 2], [1.0, 2.0 * xi2 * omega2, omega2 ** 2])
    return quartic[:0:-1].copy()


def two_oscillator_poles(omega1, omega2, xi1, xi2):
    """Poles of the two target oscillators, sorted with :func:`sort_poles`.

    Each oscillator contributes ``-xi omega +/- omega sqrt(xi^2 - 1)``.

    Parameters
    ----------
    omega1, omega2, xi1, xi2 : float
        As in :func:`two_oscillator_coefficients`.

    Returns
    -------
    numpy.ndarray of complex, shape (4,)

    Examples
    --------
    >>> two_oscillator_poles(1.0, 2.0, 1.0, 1.0).real
    array([-2., -2., -1., -1.])
    """
    poles = []
    for omega, xi in ((omega1, xi1), (omega2, xi2)):
        root = omega * np.sqrt(complex(xi ** 2 - 1.0))
        poles += [-xi * omega + root, -xi * omega - root]
    return sort_poles(poles)
