"""Observers for a plant whose state is only partly measured: observability, Luenberger gains, separation.

A Luenberger observer runs a copy of the plant model and corrects it with the measured output::

    xhat' = A xhat + B u + L (y - C xhat)

so the estimate error ``e = x - xhat`` obeys ``e' = (A - L C) e``. Choosing ``L`` is pole placement on the
*dual* pair ``(A^T, C^T)``; it is possible exactly when the observability matrix has full rank. With the
state feedback ``u = -K xhat`` the closed loop in the coordinates ``(x, e)`` is block triangular, so its poles
are those of ``A - B K`` together with those of ``A - L C`` (the separation principle).

Every function takes plain arrays, so the same code serves the flexible joint of chapters 9-11
(:class:`course.models.flexible_joint.FlexibleJoint`) and any other single-output plant.
"""
from __future__ import annotations

import numpy as np
import scipy.linalg

from course.models._linear import stable_interval  # noqa: F401 (the observer chapter's search, shared)
from course.models.timeresp import TimeResponse

__all__ = [
    "MOTOR_ANGLE",
    "observability_matrix",
    "observability_rank",
    "monic_coefficients",
    "ackermann_observer_gain",
    "observer_poles",
    "output_feedback_matrix",
    "simulate_output_feedback",
    "kalman_gain",
    "stable_interval",
]

#: Output matrix of the flexible joint when only the motor angle ``theta`` is measured (state ``[q, q', theta, theta']``).
MOTOR_ANGLE = np.array([[0.0, 0.0, 1.0, 0.0]])


def _square(A):
    A = np.asarray(A, dtype=float)
    if A.ndim != 2 or A.shape[0] != A.shape[1]:
        raise ValueError(f"A must be a square matrix, got shape {A.shape}")
    return A


def _output_row(C, n):
    C = np.atleast_2d(np.asarray(C, dtype=float))
    if C.shape != (1, n):
        raise ValueError(f"C must be one output row of {n} entries (shape (1, {n})), got shape {C.shape}")
    return C


def _gain_column(L, n, name="L"):
    L = np.asarray(L, dtype=float).reshape(-1)
    if L.shape != (n,):
        raise ValueError(f"{name} must hold {n} gains, got an array of shape {np.shape(L)}")
    return L


def observability_matrix(A, C):
    """The observability matrix ``[C; C A; ...; C A^(n-1)]`` of a single-output pair.

    Parameters
    ----------
    A : array_like, shape (n, n)
        State matrix.
    C : array_like, shape (1, n) or (n,)
        Output row.

    Returns
    -------
    numpy.ndarray, shape (n, n)
        Row ``i`` is ``C A^i``.

    Examples
    --------
    >>> observability_matrix([[0.0, 1.0], [0.0, 0.0]], [1.0, 0.0])   # position of a double integrator
    array([[1., 0.],
           [0., 1.]])
    """
    A = _square(A)
    row = _output_row(C, A.shape[0])
    rows = [row]
    for _ in range(A.shape[0] - 1):
        rows.append(rows[-1] @ A)
    return np.vstack(rows)


def observability_rank(A, C, tol=None):
    """Rank of the observability matrix, by singular values after scaling each column to unit size.

    The flexible joint's entries span many decades (``k/m`` is about 1.5e6 1/s^2 for Table 12.1), so the
    columns are scaled first: a state measured in small units should not look unobservable. Scaling columns
    does not change the rank.

    Parameters
    ----------
    A : array_like, shape (n, n)
        State matrix.
    C : array_like, shape (1, n) or (n,)
        Output row.
    tol : float, optional
        Singular values below ``tol`` times the largest count as zero (default ``n * machine epsilon * 1e3``).

    Returns
    -------
    int
        ``n`` when the pair is observable.

    Examples
    --------
    >>> observability_rank([[0.0, 1.0], [0.0, 0.0]], [1.0, 0.0])    # position seen: observable
    2
    >>> observability_rank([[0.0, 1.0], [0.0, 0.0]], [0.0, 1.0])    # speed only: the position is not
    1
    """
    O = observability_matrix(A, C)
    norms = np.linalg.norm(O, axis=0)
    O = O / np.where(norms > 0, norms, 1.0)
    s = np.linalg.svd(O, compute_uv=False)
    if tol is None:
        tol = O.shape[0] * np.finfo(float).eps * 1e3
    return int(np.sum(s > tol * s.max())) if s.max() > 0 else 0


def monic_coefficients(poles):
    """Coefficients of the monic real polynomial with the given roots, highest power first.

    Parameters
    ----------
    poles : array_like of complex
        The roots; complex ones must come with their conjugates.

    Returns
    -------
    numpy.ndarray of float, shape (len(poles) + 1,)
        ``[1, a_(n-1), ..., a_0]``.

    Examples
    --------
    >>> monic_coefficients([-1.0, -2.0])
    array([1., 3., 2.])
    >>> monic_coefficients([-1 + 2j, -1 - 2j])
    array([1., 2., 5.])
    """
    poles = np.asarray(poles, dtype=complex).reshape(-1)
    coeffs = np.poly(poles)
    scale = max(1.0, float(np.abs(coeffs).max()))
    if np.abs(coeffs.imag).max() > 1e-9 * scale:
        raise ValueError(f"the poles {poles} are not closed under complex conjugation")
    return coeffs.real.copy()


def ackermann_observer_gain(A, C, poles):
    """Observer gain ``L`` placing the eigenvalues of ``A - L C`` at ``poles`` (Ackermann's formula).

    ``L = phi(A) O^-1 e_n`` with ``phi`` the desired characteristic polynomial, ``O`` the observability
    matrix and ``e_n`` the last unit vector: Ackermann's controller formula applied to the dual pair
    ``(A^T, C^T)``. Unlike ``scipy.signal.place_poles`` it accepts repeated poles. The formula is evaluated on
    the balanced pair ``(T^-1 A T, C T)`` (``scipy.linalg.matrix_balance``, a diagonal ``T``), whose entries
    are of similar size, and mapped back, ``L = T L_balanced``.

    Parameters
    ----------
    A : array_like, shape (n, n)
        State matrix.
    C : array_like, shape (1, n) or (n,)
        Output row (one measured output).
    poles : array_like of complex, length n
        Requested observer poles (conjugate pairs complete; repeats allowed).

    Returns
    -------
    numpy.ndarray, shape (n,)
        The gains ``L`` of ``xhat' = A xhat + B u + L (y - C xhat)``.

    Raises
    ------
    ValueError
        When the pair is not observable, or the number of poles is not ``n``.

    Examples
    --------
    >>> A = [[0.0, 1.0], [0.0, 0.0]]
    >>> L = ackermann_observer_gain(A, [1.0, 0.0], [-2.0, -2.0])      # repeated poles are fine
    >>> L
    array([4., 4.])
    >>> np.linalg.eigvals(np.array(A) - np.outer(L, [1.0, 0.0])).real.round(6)
    array([-2., -2.])
    """
    A = _square(A)
    n = A.shape[0]
    C = _output_row(C, n)
    poles = np.asarray(poles, dtype=complex).reshape(-1)
    if poles.size != n:
        raise ValueError(f"expected {n} poles, got {poles.size}")
    if observability_rank(A, C) < n:
        raise ValueError("the pair (A, C) is not observable: no gain can place every pole")
    _, (scale, _) = scipy.linalg.matrix_balance(A, permute=False, separate=True)
    Ab = A * scale[None, :] / scale[:, None]              # T^-1 A T with T = diag(scale)
    Cb = C * scale[None, :]
    a = monic_coefficients(poles)
    phi = np.zeros_like(Ab)
    for coefficient in a:                                 # Horner: phi(A) = (((A + a1) A + a2) A ...)
        phi = phi @ Ab + coefficient * np.eye(n)
    e_n = np.zeros(n)
    e_n[-1] = 1.0
    Lb = phi @ np.linalg.solve(observability_matrix(Ab, Cb), e_n)
    return scale * Lb


def observer_poles(A, C, L):
    """Eigenvalues of the estimate-error dynamics ``A - L C``.

    Parameters
    ----------
    A : array_like, shape (n, n)
        State matrix.
    C : array_like, shape (1, n) or (n,)
        Output row.
    L : array_like, n gains
        Observer gain.

    Returns
    -------
    numpy.ndarray of complex, shape (n,)
        Sorted by real part, then imaginary part.

    Examples
    --------
    >>> observer_poles([[0.0, 1.0], [0.0, 0.0]], [1.0, 0.0], [3.0, 2.0]).real
    array([-2., -1.])
    """
    A = _square(A)
    n = A.shape[0]
    p = np.linalg.eigvals(A - np.outer(_gain_column(L, n), _output_row(C, n)))
    return p[np.lexsort((p.imag, p.real))]


def output_feedback_matrix(A, B, C, K, L, A_real=None):
    """State matrix of plant and observer under ``u = -K xhat``, in the coordinates ``(x, e)``, ``e = x - xhat``.

    ::

        x' = (A_real - B K) x + B K e
        e' = (A_real - A) x + (A - L C) e

    The observer uses the model ``A``; the plant may differ (``A_real``), which is how a wrong stiffness
    enters. With ``A_real = A`` the matrix is block triangular and its eigenvalues are those of ``A - B K`` and
    ``A - L C`` together (the separation principle). The coordinates ``(x, e)`` also keep the eigenvalue
    computation accurate when ``L`` is huge: ``L`` then appears in one block only.

    Parameters
    ----------
    A : array_like, shape (n, n)
        The model's state matrix (used by the observer and the design).
    B : array_like, shape (n, 1)
        Input matrix (the same for model and plant).
    C : array_like, shape (1, n)
        Output row.
    K : array_like, n gains
        State feedback ``u = -K xhat``.
    L : array_like, n gains
        Observer gain.
    A_real : array_like, shape (n, n), optional
        The real plant's state matrix (default: the model).

    Returns
    -------
    numpy.ndarray, shape (2n, 2n)

    Examples
    --------
    >>> A, B, C = [[0.0, 1.0], [0.0, 0.0]], [[0.0], [1.0]], [[1.0, 0.0]]
    >>> M = output_feedback_matrix(A, B, C, [1.0, 2.0], [4.0, 4.0])
    >>> np.sort(np.linalg.eigvals(M).real).round(5)          # -1, -1 (controller) and -2, -2 (observer)
    array([-2., -2., -1., -1.])
    """
    A = _square(A)
    n = A.shape[0]
    A_real = A if A_real is None else _square(A_real)
    B = np.asarray(B, dtype=float).reshape(n, 1)
    C = _output_row(C, n)
    BK = B @ _gain_column(K, n, "K")[None, :]
    LC = np.outer(_gain_column(L, n), C)
    return np.block([[A_real - BK, BK], [A_real - A, A - LC]])


def simulate_output_feedback(A, B, C, K, L, x0, xhat0, t, A_real=None):
    """Plant and observer from ``(x0, xhat0)`` under ``u = -K xhat``, exact at the times ``t`` (matrix exponential).

    Parameters
    ----------
    A, B, C, K, L, A_real
        As in :func:`output_feedback_matrix`.
    x0 : array_like, n values
        Initial state of the plant.
    xhat0 : array_like, n values
        Initial estimate (often zero: the observer does not know where the plant starts).
    t : array_like
        Time points [s], increasing and evenly spaced (the response starts at ``t[0]``).

    Returns
    -------
    TimeResponse
        Unpacks as ``t, y``: the time points [s] and the measured output ``y = C x``; ``x``, shape
        (len(t), n), is the plant state, ``u``, shape (len(t),), the input ``-K xhat``, and the
        signal ``xhat``, shape (len(t), n), the estimate.

    Examples
    --------
    >>> A, B, C = [[0.0, 1.0], [0.0, 0.0]], [[0.0], [1.0]], [[1.0, 0.0]]
    >>> resp = simulate_output_feedback(A, B, C, [1.0, 2.0], [4.0, 4.0], [1.0, 0.0], [0.0, 0.0],
    ...                                 np.linspace(0.0, 10.0, 101))
    >>> x, xhat = resp.x, resp.xhat
    >>> bool(np.abs(x[-1]).max() < 1e-2 and np.abs(x[-1] - xhat[-1]).max() < 1e-4)
    True
    """
    M = output_feedback_matrix(A, B, C, K, L, A_real)
    n = M.shape[0] // 2
    t = np.asarray(t, dtype=float).reshape(-1)
    x0 = _gain_column(x0, n, "x0")
    z = np.concatenate([x0, x0 - _gain_column(xhat0, n, "xhat0")])
    out = np.empty((t.size, 2 * n))
    out[0] = z
    if t.size > 1:
        steps = np.diff(t)
        if steps[0] <= 0 or not np.allclose(steps, steps[0], rtol=1e-9, atol=0.0):
            raise ValueError("t must be increasing and evenly spaced")
        phi = scipy.linalg.expm(M * steps[0])
        for i in range(1, t.size):
            out[i] = phi @ out[i - 1]
    x, e = out[:, :n], out[:, n:]
    xhat = x - e
    return TimeResponse(t, x @ _output_row(C, n)[0], x=x, u=-xhat @ _gain_column(K, n, "K"),
                        signals={"xhat": xhat})


def kalman_gain(A, G, C, QN, RN):
    """Steady-state Kalman gain for ``x' = A x + B u + G w``, ``y = C x + v`` (white noises of intensities ``QN``, ``RN``).

    Solves the filter Riccati equation ``A P + P A^T - P C^T RN^-1 C P + G QN G^T = 0`` (the dual of the LQR's)
    with ``scipy.linalg.solve_continuous_are`` and returns ``L = P C^T RN^-1``.

    Parameters
    ----------
    A : array_like, shape (n, n)
        State matrix.
    G : array_like, shape (n, p)
        How the process noise enters.
    C : array_like, shape (1, n)
        Output row.
    QN : array_like, shape (p, p) or float
        Process-noise intensity.
    RN : float
        Measurement-noise intensity.

    Returns
    -------
    L : numpy.ndarray, shape (n,)
        The Kalman gain (an observer gain: ``A - L C`` is stable).
    P : numpy.ndarray, shape (n, n)
        Steady-state covariance of the estimate error.

    Examples
    --------
    >>> L, P = kalman_gain([[0.0, 1.0], [0.0, 0.0]], [[0.0], [1.0]], [[1.0, 0.0]], 1.0, 1.0)
    >>> L.round(6)                       # double integrator: L = [sqrt 2, 1]
    array([1.414214, 1.      ])
    """
    A = _square(A)
    n = A.shape[0]
    C = _output_row(C, n)
    G = np.asarray(G, dtype=float).reshape(n, -1)
    QN = np.atleast_2d(np.asarray(QN, dtype=float))
    RN = np.atleast_2d(np.asarray(RN, dtype=float))
    P = scipy.linalg.solve_continuous_are(A.T, C.T, G @ QN @ G.T, RN)
    L = (P @ C.T @ np.linalg.inv(RN)).reshape(n)
    return L, P

