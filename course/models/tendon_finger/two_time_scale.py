"""Singular perturbation: the force loop with the link frozen, the link loop with ideal forces, the test of both.

:func:`closed_loop_matrix` is the full linearised loop; :func:`singular_perturbation_test` and
:func:`singular_perturbation_holds` apply the speed-ratio, slow-pole-error and sampled-stability criteria.
"""
from __future__ import annotations

import dataclasses

import numpy as np
import scipy.linalg
import scipy.optimize

from course.models.tendon_finger.control import FingerController, force_gains_for_bandwidth, impedance_gains
from course.models.tendon_finger.plant import (CONTROL_DELAY, _NOMINAL_PRETENSION, _diag, default_finger,
                                               positive_null_vector)  # noqa: F401 (examples)

__all__ = [
    "SP_MIN_RATIO",
    "SP_MAX_ERROR",
    "closed_loop_matrix",
    "boundary_layer_poles",
    "reduced_poles",
    "time_scale_ratio",
    "slow_pole_error",
    "singular_perturbation_test",
    "singular_perturbation_holds",
    "sampled_spectral_radius",
    "fastest_stable_force_loop",
]


#: Smallest time-scale ratio ``1/epsilon`` at which the two-time-scale picture is trusted (chapter 8, lab 5).
SP_MIN_RATIO = 5.0


#: Largest relative slow-pole error at which the reduced model is trusted (chapter 8, lab 5).
SP_MAX_ERROR = 0.2


def _tendon_stiffness_matrix(ctrl):
    fg = ctrl.finger
    f0 = ctrl.pretension * positive_null_vector(fg.P)
    return np.diag(fg.tendon.stiffness_at_force(f0))


def _linear_friction(fg):
    # slope of the smoothed Coulomb friction at rest, plus the viscous part
    return np.diag(fg.motor_viscous + fg.motor_coulomb / fg.coulomb_velocity)


def closed_loop_matrix(ctrl):
    """State matrix of the whole loop (finger + force control + impedance), linearised at rest.

    State ``x = [theta (m), q (n), theta' (m), q' (n)]`` around :meth:`FingerController.equilibrium`
    (regulation, ``q_des = 0``); sampling and delay are ignored.

    Parameters
    ----------
    ctrl : FingerController

    Returns
    -------
    numpy.ndarray, shape (2(m+n), 2(m+n))

    Examples
    --------
    >>> fg = default_finger()
    >>> Kp, Kd = force_gains_for_bandwidth(fg, 300.0)
    >>> A = closed_loop_matrix(FingerController(fg, Kp, Kd))
    >>> A.shape, bool(np.linalg.eigvals(A).real.max() < 0)
    ((6, 6), True)
    """
    fg = ctrl.finger
    m, n = fg.m, fg.n
    E, P, Kt = fg.E, fg.P, _tendon_stiffness_matrix(ctrl)
    Kp, Kd = _diag(ctrl.Kp, m, "Kp"), _diag(ctrl.Kd, m, "Kd")
    Kpi, Kdi = _diag(ctrl.Kp_imp, n, "Kp_imp"), _diag(ctrl.Kd_imp, n, "Kd_imp")
    F = np.linalg.pinv(P.T)
    Ei, Kti = np.linalg.inv(E), np.linalg.inv(Kt)
    ff = 1.0 if ctrl.feedforward else 0.0
    D = _linear_friction(fg)
    Dc = D if ctrl.friction_compensation else 0 * D
    # d f_des = F (-Kpi dq - Kdi dq'); d theta_des = E^-1 (Kt^-1 d f_des + P dq)
    fq, fqd = -F @ Kpi, -F @ Kdi
    th_q = Ei @ (Kti @ fq + P)
    th_qd = Ei @ Kti @ fqd
    mot_th = -E @ Kt @ E - E @ Kp
    mot_q = E @ Kt @ P + ff * E @ fq + E @ Kp @ th_q
    mot_thd = -E @ Kd + Dc - D
    mot_qd = ff * E @ fqd + E @ Kp @ th_qd + (E @ Kd @ Ei @ P if ctrl.relative_damping else 0.0)
    Bi, Mi = np.linalg.inv(fg.B), np.linalg.inv(fg.link_inertia)
    top = np.hstack([np.zeros((m + n, m + n)), np.eye(m + n)])
    motor = Bi @ np.hstack([mot_th, mot_q, mot_thd, mot_qd])
    link = Mi @ np.hstack([P.T @ Kt @ E, -P.T @ Kt @ P, np.zeros((n, m)), -np.diag(fg.link_viscous)])
    return np.vstack([top, motor, link])


def boundary_layer_poles(ctrl):
    """Poles of the force loop with the link frozen (eq. 11.1 with ``q0`` constant): the fast subsystem.

    Roots of ``B s^2 + (E Kd + D - D_hat) s + (E K_t E + E Kp)``, ``K_t = diag(phi')``.

    Parameters
    ----------
    ctrl : FingerController
        The finger and its force and impedance gains.

    Returns
    -------
    numpy.ndarray of complex, shape (2m,)
        The fast poles [rad/s].

    Examples
    --------
    >>> fg = default_finger()
    >>> Kp, Kd = force_gains_for_bandwidth(fg, 300.0)
    >>> np.round(np.abs(boundary_layer_poles(FingerController(fg, Kp, Kd))), 6)
    array([300., 300., 300., 300.])
    """
    fg = ctrl.finger
    m = fg.m
    E, Kt = fg.E, _tendon_stiffness_matrix(ctrl)
    D = _linear_friction(fg)
    Dc = D if ctrl.friction_compensation else 0 * D
    K = E @ Kt @ E + E @ _diag(ctrl.Kp, m, "Kp")
    C = E @ _diag(ctrl.Kd, m, "Kd") + D - Dc
    Bi = np.linalg.inv(fg.B)
    A = np.block([[np.zeros((m, m)), np.eye(m)], [-Bi @ K, -Bi @ C]])
    return np.linalg.eigvals(A)


def reduced_poles(ctrl):
    """Poles of the link under the impedance law with ideal tendon forces: the slow subsystem.

    Roots of ``M s^2 + (Kd_imp + D_q) s + Kp_imp`` (eq. 11.15 plus the joint friction).

    Parameters
    ----------
    ctrl : FingerController
        The finger and its force and impedance gains.

    Returns
    -------
    numpy.ndarray of complex, shape (2n,)
        The slow poles [rad/s].

    Examples
    --------
    >>> fg = default_finger()
    >>> Kp, Kd = force_gains_for_bandwidth(fg, 300.0)
    >>> np.round(np.abs(reduced_poles(FingerController(fg, Kp, Kd, 1e-3, 1.2e-5))), 3)
    array([50., 50.])
    """
    fg = ctrl.finger
    n = fg.n
    Mi = np.linalg.inv(fg.link_inertia)
    K, C = _diag(ctrl.Kp_imp, n, "Kp_imp"), _diag(ctrl.Kd_imp, n, "Kd_imp") + np.diag(fg.link_viscous)
    return np.linalg.eigvals(np.block([[np.zeros((n, n)), np.eye(n)], [-Mi @ K, -Mi @ C]]))


def time_scale_ratio(ctrl):
    """``1/epsilon``: slowest force-loop pole over fastest link-loop pole (magnitudes).

    Parameters
    ----------
    ctrl : FingerController
        The finger and its force and impedance gains.

    Returns
    -------
    float
        ``min |fast pole| / max |slow pole|``; the reduction is trustworthy when it is large.

    Examples
    --------
    >>> fg = default_finger()
    >>> Kp, Kd = force_gains_for_bandwidth(fg, 300.0)
    >>> round(time_scale_ratio(FingerController(fg, Kp, Kd, 1e-3, 1.2e-5)), 6)
    6.0
    """
    return float(np.abs(boundary_layer_poles(ctrl)).min() / np.abs(reduced_poles(ctrl)).max())


def slow_pole_error(ctrl, A=None):
    """How far the full loop's slowest ``2n`` poles are from the reduced model's (relative).

    For each pole ``p`` of :func:`reduced_poles`, the distance to the nearest of the ``2n`` slowest
    poles of :func:`closed_loop_matrix`, divided by ``|p|``; the largest such ratio is returned.
    Zero when the singular-perturbation reduction is exact.

    Parameters
    ----------
    ctrl : FingerController
    A : array_like, optional
        A closed-loop state matrix to use instead of :func:`closed_loop_matrix`.

    Returns
    -------
    float

    Examples
    --------
    >>> fg = default_finger()
    >>> Kp, Kd = force_gains_for_bandwidth(fg, 1000.0)
    >>> soft, stiff = (FingerController(fg, Kp, Kd, 4e-3, 2.4e-5, pretension=p) for p in (13.0, 42.0))
    >>> bool(slow_pole_error(soft) < slow_pole_error(stiff))
    True
    """
    n = ctrl.finger.n
    full = np.linalg.eigvals(closed_loop_matrix(ctrl) if A is None else np.asarray(A, float))
    slow = full[np.argsort(np.abs(full))][:2 * n]
    red = reduced_poles(ctrl)
    return float(max(np.abs(slow - p).min() / abs(p) for p in red))


def singular_perturbation_test(A_closed, fast_poles, M, Kp_imp, Kd_imp, D_q, spectral_radius,
                               min_ratio=SP_MIN_RATIO, max_error=SP_MAX_ERROR):
    """The kit's one definition of "the singular-perturbation picture holds", from arrays (lab 5 part D).

    Three conditions, all needed:

    1. the time scales are separated: ``min |fast pole| / max |reduced pole| >= min_ratio``;
    2. the reduced model describes the full loop: for each pole ``p`` of ``M s^2 + (Kd_imp + D_q) s + Kp_imp``,
       the distance to the nearest of the ``2n`` slowest eigenvalues of ``A_closed``, over ``|p|``; the largest
       of these (the *slow-pole error*) is ``<= max_error``;
    3. the loop that really runs (sampled, with its delay) is stable: ``spectral_radius < 1``.

    Parameters
    ----------
    A_closed : array_like, shape (N, N)
        State matrix of the whole linearised loop (:func:`closed_loop_matrix`).
    fast_poles : array_like
        Poles of the force loop with the link frozen (:func:`boundary_layer_poles`).
    M, Kp_imp, Kd_imp, D_q : float or array_like, shape (n, n)
        Link inertia, impedance stiffness and damping, joint friction.
    spectral_radius : float
        Spectral radius of the sampled, delayed loop (:func:`sampled_spectral_radius`).
    min_ratio, max_error : float, optional
        Thresholds, :data:`SP_MIN_RATIO` and :data:`SP_MAX_ERROR` by default.

    Returns
    -------
    (bool, dict)
        The verdict and ``{"ratio", "error", "spectral_radius"}``.

    Examples
    --------
    >>> A = np.diag([-10.0, -10.0, -1000.0, -1000.0])
    >>> singular_perturbation_test(A, [-1000.0, -1000.0], 1.0, 100.0, 20.0, 0.0, 0.5)[0]
    True
    >>> singular_perturbation_test(A, [-1000.0, -1000.0], 1.0, 100.0, 20.0, 0.0, 1.02)[0]
    False
    """
    M, Kpi, Kdi, Dq = (np.atleast_2d(np.asarray(v, float)) for v in (M, Kp_imp, Kd_imp, D_q))
    n = M.shape[0]
    if Dq.shape != M.shape:     # a joint friction given per joint
        Dq = np.diag(np.ravel(Dq)) if Dq.size == n else Dq * np.eye(n)
    Mi = np.linalg.inv(M)
    red = np.linalg.eigvals(np.block([[np.zeros((n, n)), np.eye(n)], [-Mi @ Kpi, -Mi @ (Kdi + Dq)]]))
    full = np.linalg.eigvals(np.asarray(A_closed, float))
    slow = full[np.argsort(np.abs(full))][:2 * n]
    error = float(max(np.abs(slow - p).min() / abs(p) for p in red))
    ratio = float(np.abs(np.asarray(fast_poles)).min() / np.abs(red).max())
    rho = float(spectral_radius)
    ok = bool(ratio >= min_ratio and error <= max_error and rho < 1.0)
    return ok, {"ratio": ratio, "error": error, "spectral_radius": rho}


def singular_perturbation_holds(ctrl, min_ratio=SP_MIN_RATIO, max_error=SP_MAX_ERROR, sample_time=CONTROL_DELAY,
                                delay_samples=1):
    """Whether the two-time-scale reduction describes the loop (:func:`singular_perturbation_test` on a controller).

    Separated time scales, slow poles as designed, and a sampled, delayed loop that is stable.

    Parameters
    ----------
    ctrl : FingerController
    min_ratio : float
        Smallest acceptable :func:`time_scale_ratio`.
    max_error : float
        Largest acceptable :func:`slow_pole_error`.
    sample_time : float, optional
        Control sample time [s] (:func:`sampled_spectral_radius`).
    delay_samples : int, optional
        Delay in whole samples.

    Returns
    -------
    (bool, dict)
        The verdict and ``{"ratio": ..., "error": ..., "spectral_radius": ...}``.

    Examples
    --------
    >>> fg = default_finger()
    >>> Kp, Kd = force_gains_for_bandwidth(fg, 1000.0)
    >>> ok, info = singular_perturbation_holds(FingerController(fg, Kp, Kd, 4e-3, 2.4e-5))
    >>> ok, round(info["ratio"], 6), round(info["error"], 3)
    (False, 10.0, 0.419)
    """
    fg = ctrl.finger
    return singular_perturbation_test(closed_loop_matrix(ctrl), boundary_layer_poles(ctrl), fg.link_inertia,
                                      ctrl.Kp_imp, ctrl.Kd_imp, fg.link_viscous,
                                      sampled_spectral_radius(ctrl, sample_time, delay_samples),
                                      min_ratio, max_error)


def _plant_and_feedback(ctrl):
    """Split the linearised loop into plant ``(A_p, B_u)`` and state feedback ``u = K x`` on the motor torques."""
    fg = ctrl.finger
    m, n = fg.m, fg.n
    zero = dataclasses.replace(ctrl, Kp=0 * np.asarray(ctrl.Kp, float), Kd=0 * np.asarray(ctrl.Kd, float),
                               Kp_imp=0 * np.asarray(ctrl.Kp_imp, float), Kd_imp=0 * np.asarray(ctrl.Kd_imp, float),
                               feedforward=False, friction_compensation=False)
    A_p = closed_loop_matrix(zero)
    B_u = np.zeros((2 * (m + n), m))
    B_u[m + n:2 * m + n] = np.linalg.inv(fg.B)
    # the controller only adds motor accelerations B^-1 u, so K is read off those rows
    K = fg.B @ (closed_loop_matrix(ctrl) - A_p)[m + n:2 * m + n]
    return A_p, B_u, K


def sampled_spectral_radius(ctrl, sample_time=CONTROL_DELAY, delay_samples=1):
    """Spectral radius of the linearised loop under sample-and-hold control with a delay of whole samples.

    The plant is discretised exactly with a zero-order hold; the torque computed from sample ``k``
    is applied during sample ``k + delay_samples``. The loop is stable when the radius is below 1.

    Parameters
    ----------
    ctrl : FingerController
    sample_time : float
        s.
    delay_samples : int
        >= 0.

    Returns
    -------
    float

    Examples
    --------
    >>> fg = default_finger()
    >>> Kp, Kd = force_gains_for_bandwidth(fg, 1000.0)
    >>> bool(sampled_spectral_radius(FingerController(fg, Kp, Kd, 4e-3, 2.4e-5)) < 1)
    True
    """
    A_p, B_u, K = _plant_and_feedback(ctrl)
    N, m = B_u.shape
    big = scipy.linalg.expm(np.block([[A_p, B_u], [np.zeros((m, N + m))]]) * sample_time)
    Phi, Gam = big[:N, :N], big[:N, N:]
    d = int(delay_samples)
    if d == 0:
        return float(np.abs(np.linalg.eigvals(Phi + Gam @ K)).max())
    # state [x_k, u_{k-d}, ..., u_{k-1}]
    size = N + d * m
    F = np.zeros((size, size))
    F[:N, :N] = Phi
    F[:N, N:N + m] = Gam
    for i in range(d - 1):
        F[N + i * m:N + (i + 1) * m, N + (i + 1) * m:N + (i + 2) * m] = np.eye(m)
    F[N + (d - 1) * m:, :N] = K
    return float(np.abs(np.linalg.eigvals(F)).max())


def fastest_stable_force_loop(finger, k_imp=4e-3, pretension=_NOMINAL_PRETENSION, zeta=0.7,
                              sample_time=CONTROL_DELAY, delay_samples=1, bounds=(100.0, 1e4)):
    """Largest force-loop bandwidth [rad/s] of :func:`force_gains_for_bandwidth` the sampled, delayed loop tolerates.

    Bisection on :func:`sampled_spectral_radius` = 1 (impedance from :func:`impedance_gains`).

    Parameters
    ----------
    finger : TendonFinger
        The finger.
    k_imp : float, optional
        Impedance stiffness [N m/rad] (its damping from :func:`impedance_gains`).
    pretension : float, optional
        Pretension [N].
    zeta : float, optional
        Damping ratio of the force loops.
    sample_time : float, optional
        Control sample time [s].
    delay_samples : int, optional
        Delay in whole samples.
    bounds : tuple of float, optional
        ``(low, high)`` bracket of bandwidths searched [rad/s].

    Returns
    -------
    float

    Raises
    ------
    ValueError
        If the loop is already unstable at the lower bound.

    Notes
    -----
    Returns the upper bound itself when the loop is still stable there.

    Examples
    --------
    >>> w = fastest_stable_force_loop(default_finger())
    >>> bool(1000.0 < w < 2000.0)
    True
    """
    Kpi, Kdi = impedance_gains(finger, k_imp)

    def radius(w):
        Kp, Kd = force_gains_for_bandwidth(finger, w, zeta, pretension)
        return sampled_spectral_radius(FingerController(finger, Kp, Kd, Kpi, Kdi, pretension=pretension),
                                       sample_time, delay_samples) - 1.0
    lo, hi = bounds
    if radius(lo) >= 0:
        raise ValueError(f"the loop is unstable already at {lo} rad/s")
    if radius(hi) < 0:
        return float(hi)
    return float(scipy.optimize.brentq(radius, lo, hi, xtol=1e-3))
