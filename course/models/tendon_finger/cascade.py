"""Lyapunov functions of the force and impedance loops and the cascade's stability condition (the Schur complement).
"""
from __future__ import annotations

import types

import numpy as np
import scipy.linalg

from course.models.tendon_finger.plant import _diag, default_finger  # noqa: F401 (examples)

__all__ = [
    "force_lyapunov",
    "impedance_lyapunov",
    "force_error_matrix",
    "cascade_W",
    "printed_W",
    "schur_condition",
    "cascade_G",
    "cascade_system",
    "cascade_lyapunov",
]


def force_lyapunov(finger, theta, theta_dot, theta_des, Kp, q=0.0):
    """Lyapunov function of the force loop (eq. 11.5, written with the stretch and ``E``).

    ``V = 1/2 theta'^T B theta' + sum[Psi(s) - Psi(s_d) - phi(s_d)(s - s_d)] + 1/2 e^T E Kp e``,
    with ``Psi`` the tendon energy, ``s`` the stretch, ``s_d`` its desired value and
    ``e = theta - theta_des``. Along the link-held loop with desired-force feedforward and exact
    friction compensation ``V' = -theta'^T E Kd theta'``.

    Parameters
    ----------
    finger : TendonFinger
        The finger.
    theta, theta_dot, theta_des : array_like, shape (m,)
        Motor positions [rad], velocities [rad/s] and desired positions [rad].
    Kp : float or array_like, shape (m,)
        Force loop position gain [N/rad].
    q : float or array_like, shape (n,), optional
        Joint positions (held) [rad].

    Returns
    -------
    float

    Examples
    --------
    >>> fg = default_finger()
    >>> th = fg.motor_positions_for_forces([20.0, 20.0], [0.0])
    >>> force_lyapunov(fg, th, [0.0, 0.0], th, 100.0)
    0.0
    """
    th, thd, thdes = (np.asarray(v, float) for v in (theta, theta_dot, theta_des))
    s, sd = finger.stretch(th, q), finger.stretch(thdes, q)
    law = finger.tendon
    gamma = np.sum(law.energy(s) - law.energy(sd) - law.force(sd) * (s - sd))
    e = th - thdes
    return float(0.5 * thd @ (finger.motor_inertia * thd) + gamma
                 + 0.5 * e @ (finger.pulley * np.broadcast_to(np.asarray(Kp, float), e.shape) * e))


def impedance_lyapunov(M, Kp_imp, q, q_dot, q_des=0.0):
    """Lyapunov function of the impedance loop (eq. 11.11): ``1/2 q'^T M q' + 1/2 e^T Kp_imp e``.

    Parameters
    ----------
    M : array_like
        Link inertia [kg m^2] (scalar, diagonal or n x n).
    Kp_imp : array_like
        Impedance stiffness [N m/rad] (scalar, diagonal or n x n).
    q, q_dot : array_like, shape (n,)
        Joint positions [rad] and velocities [rad/s].
    q_des : float or array_like, shape (n,), optional
        Joint target [rad].

    Returns
    -------
    float
        ``V`` in J.

    Examples
    --------
    >>> impedance_lyapunov([[2.0]], 4.0, [1.0], [1.0])
    3.0
    """
    q = np.atleast_1d(np.asarray(q, float))
    n = q.size
    e = q - np.broadcast_to(np.asarray(q_des, float), (n,))
    qd = np.atleast_1d(np.asarray(q_dot, float))
    return float(0.5 * qd @ _diag(M, n, "M") @ qd + 0.5 * e @ _diag(Kp_imp, n, "Kp_imp") @ e)


def force_error_matrix(Bf, Kp_f, Kd_f, m=None):
    """State matrix of the force error ``B_f e'' + Kd_f e' + Kp_f e = 0`` (eq. 11.16 corrected), state ``[e, e']``.

    Parameters
    ----------
    Bf, Kp_f, Kd_f : array_like
        Scalars, diagonals or m x m matrices.
    m : int, optional
        Number of tendons; inferred from the first non-scalar argument, else 1.

    Returns
    -------
    numpy.ndarray, shape (2m, 2m)
        ``[[0, I], [-Bf^-1 Kp_f, -Bf^-1 Kd_f]]``.

    Examples
    --------
    >>> np.round(np.linalg.eigvals(force_error_matrix(1.0, 4.0, 4.0)), 6)
    array([-2., -2.])
    """
    if m is None:
        sizes = [np.asarray(a).shape[0] for a in (Bf, Kp_f, Kd_f) if np.ndim(a) > 0]
        m = sizes[0] if sizes else 1
    Bi = np.linalg.inv(_diag(Bf, m, "Bf"))
    return np.block([[np.zeros((m, m)), np.eye(m)],
                     [-Bi @ _diag(Kp_f, m, "Kp_f"), -Bi @ _diag(Kd_f, m, "Kd_f")]])


def cascade_W(Kd_imp, P, G):
    """Block matrix ``W = [[Kd_imp, P^T/2], [P/2, G]]`` of ``V' = -w^T W w`` (eq. 11.21 with ``+G``).

    Parameters
    ----------
    Kd_imp : array_like, shape (n, n)
    P : array_like, shape (m, n)
    G : array_like, shape (m, m)

    Returns
    -------
    numpy.ndarray, shape (n+m, n+m)

    Examples
    --------
    >>> cascade_W(1.0, [[1.0], [-1.0]], 2.0).tolist()
    [[1.0, 0.5, -0.5], [0.5, 2.0, 0.0], [-0.5, 0.0, 2.0]]
    """
    P = np.atleast_2d(np.asarray(P, float))
    m, n = P.shape
    return np.block([[_diag(Kd_imp, n, "Kd_imp"), P.T / 2], [P / 2, _diag(G, m, "G")]])


def printed_W(Kd_imp, P, G):
    """``W`` exactly as eq. 11.21 prints it, with ``-G`` in the lower block (kept for the errata).

    Parameters
    ----------
    Kd_imp : array_like, shape (n, n)
        Impedance damping (scalar or diagonal allowed).
    P : array_like, shape (m, n)
        Coupling matrix.
    G : array_like, shape (m, m)
        The weight of the force error in the Lyapunov function (scalar or diagonal allowed).

    Returns
    -------
    numpy.ndarray, shape (n+m, n+m)
        ``[[Kd_imp, P^T/2], [P/2, -G]]``.

    Examples
    --------
    >>> bool(np.linalg.eigvalsh(printed_W(1.0, [[1.0], [-1.0]], 2.0)).min() < 0)   # never positive definite
    True
    """
    P = np.atleast_2d(np.asarray(P, float))
    m, n = P.shape
    return np.block([[_diag(Kd_imp, n, "Kd_imp"), P.T / 2], [P / 2, -_diag(G, m, "G")]])


def schur_condition(Kd_imp, P, G):
    """Schur test for ``W > 0``: ``Kd_imp > 0``, ``G > 0`` and ``Kd_imp - 1/4 P^T G^-1 P > 0``.

    Parameters
    ----------
    Kd_imp : array_like, shape (n, n)
    P : array_like, shape (m, n)
    G : array_like, shape (m, m)

    Returns
    -------
    (bool, dict)
        Whether the condition holds, and the margins: smallest eigenvalues of ``Kd_imp`` ("Kd"),
        of ``G`` ("G") and of the Schur complement ("schur").

    Examples
    --------
    >>> ok, margins = schur_condition(1.0, [[1.0], [-1.0]], 1.0)
    >>> ok, round(margins["schur"], 6)
    (True, 0.5)
    """
    P = np.atleast_2d(np.asarray(P, float))
    m, n = P.shape
    Kd, G = _diag(Kd_imp, n, "Kd_imp"), _diag(G, m, "G")
    sym = lambda X: (X + X.T) / 2  # noqa: E731 -- the test is about the symmetric part
    eg = float(np.linalg.eigvalsh(sym(G)).min())
    ek = float(np.linalg.eigvalsh(sym(Kd)).min())
    if eg <= 0:
        return False, {"Kd": ek, "G": eg, "schur": -np.inf}
    S = Kd - 0.25 * P.T @ np.linalg.solve(G, P)
    es = float(np.linalg.eigvalsh(sym(S)).min())
    return bool(ek > 0 and es > 0), {"Kd": ek, "G": eg, "schur": es}


def cascade_G(Kd_imp, P, factor=2.0):
    """A ``G = c I`` that satisfies :func:`schur_condition`, ``factor`` times the smallest such ``c``.

    ``Kd - P^T P / (4c) > 0`` exactly when ``c > lambda_max(Kd^-1/2 P^T P Kd^-1/2) / 4``.

    Parameters
    ----------
    Kd_imp : array_like, shape (n, n)
        Must be symmetric positive definite.
    P : array_like, shape (m, n)
    factor : float
        > 1 for a strict margin.

    Returns
    -------
    numpy.ndarray, shape (m, m)

    Examples
    --------
    >>> G = cascade_G(1.0, [[1.0], [-1.0]])
    >>> G.round(6).tolist(), schur_condition(1.0, [[1.0], [-1.0]], G)[0]
    ([[1.0, 0.0], [0.0, 1.0]], True)
    """
    P = np.atleast_2d(np.asarray(P, float))
    m, n = P.shape
    Kd = _diag(Kd_imp, n, "Kd_imp")
    w, V = np.linalg.eigh((Kd + Kd.T) / 2)
    if w.min() <= 0:
        raise ValueError(f"expected a positive definite Kd_imp, got eigenvalues {w}")
    Kih = V @ np.diag(w ** -0.5) @ V.T
    c_min = np.linalg.eigvalsh(Kih @ P.T @ P @ Kih).max() / 4
    return factor * c_min * np.eye(m)


def cascade_system(M, Kp_imp, Kd_imp, P, Bf, Kp_f, Kd_f):
    """Linear cascade: link impedance driven by the force error (eq. 11.16 corrected).

    ``M q'' + Kd_imp q' + Kp_imp q = -P^T e`` and ``B_f e'' + Kd_f e' + Kp_f e = 0`` with
    ``e = f_des - f_t``; state ``z = [q, q', e, e']``.

    Parameters
    ----------
    M : array_like
        Link inertia (n x n; scalar or diagonal allowed) [kg m^2].
    Kp_imp, Kd_imp : array_like
        Impedance stiffness [N m/rad] and damping [N m s/rad].
    P : array_like, shape (m, n)
        Coupling matrix [m/rad].
    Bf, Kp_f, Kd_f : array_like
        Inertia, stiffness and damping of the force-error dynamics (m x m; scalars or diagonals allowed).

    Returns
    -------
    numpy.ndarray
        State matrix, shape (2n+2m, 2n+2m).

    Examples
    --------
    >>> A = cascade_system(4e-7, 4e-3, 2.4e-5, [[0.005], [-0.005]], 1.0, 1e6, 1400.0)
    >>> A.shape, bool(np.linalg.eigvals(A).real.max() < 0)
    ((6, 6), True)
    """
    P = np.atleast_2d(np.asarray(P, float))
    m, n = P.shape
    Mi = np.linalg.inv(_diag(M, n, "M"))
    Af = force_error_matrix(Bf, Kp_f, Kd_f, m)
    link = np.block([[np.zeros((n, n)), np.eye(n)],
                     [-Mi @ _diag(Kp_imp, n, "Kp_imp"), -Mi @ _diag(Kd_imp, n, "Kd_imp")]])
    couple = np.block([[np.zeros((n, 2 * m))], [-Mi @ P.T, np.zeros((n, m))]])
    return np.block([[link, couple], [np.zeros((2 * m, 2 * n)), Af]])


def cascade_lyapunov(M, Kp_imp, Kd_imp, P, Bf, Kp_f, Kd_f, G=None, Q_rate=None):
    """Quadratic Lyapunov function of :func:`cascade_system` built from the Schur condition.

    ``V = 1/2 q'^T M q' + 1/2 q^T Kp_imp q + xi^T S xi`` with ``xi = [e, e']`` and ``S`` solving
    ``A_f^T S + S A_f = -diag(G, Q_rate)``. Then ``V' = -w^T W_full w`` with
    ``w = [q', e, e']`` and ``W_full = [[Kd_imp, P^T/2, 0], [P/2, G, 0], [0, 0, Q_rate]]``, positive
    definite exactly when :func:`schur_condition` holds.

    Parameters
    ----------
    M, Kp_imp, Kd_imp, P, Bf, Kp_f, Kd_f
        As in :func:`cascade_system`.
    G : array_like, optional
        Default :func:`cascade_G`.
    Q_rate : array_like, optional
        Weight on ``e'``; default identity.

    Returns
    -------
    types.SimpleNamespace
        ``V`` (callable on the state ``z``), ``X`` (the matrix of ``V = z^T X z``), ``S``, ``G``,
        ``W_full`` and ``holds`` (the Schur verdict).

    Examples
    --------
    >>> lyap = cascade_lyapunov(4e-7, 4e-3, 2.4e-5, [[0.005], [-0.005]], 1.0, 1e6, 1400.0)
    >>> lyap.holds, bool(np.linalg.eigvalsh(lyap.W_full).min() > 0)
    (True, True)
    """
    P = np.atleast_2d(np.asarray(P, float))
    m, n = P.shape
    G = cascade_G(Kd_imp, P) if G is None else _diag(G, m, "G")
    Qr = np.eye(m) if Q_rate is None else _diag(Q_rate, m, "Q_rate")
    Af = force_error_matrix(Bf, Kp_f, Kd_f, m)
    Q = scipy.linalg.block_diag(G, Qr)
    S = scipy.linalg.solve_continuous_lyapunov(Af.T, -Q)
    S = (S + S.T) / 2
    X = scipy.linalg.block_diag(0.5 * _diag(Kp_imp, n, "Kp_imp"), 0.5 * _diag(M, n, "M"), S)
    W_full = np.zeros((n + 2 * m, n + 2 * m))
    W_full[:n + m, :n + m] = cascade_W(Kd_imp, P, G)
    W_full[n + m:, n + m:] = Qr
    holds, _ = schur_condition(Kd_imp, P, G)
    return types.SimpleNamespace(V=lambda z: float(np.asarray(z) @ X @ np.asarray(z)), X=X, S=S, G=G,
                                 W_full=W_full, holds=holds)
