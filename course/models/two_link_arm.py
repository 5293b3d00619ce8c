"""Planar two-link arm: Lagrangian dynamics, kinematics and the computed-torque compensator.

The links carry point masses at their far ends (the arm of Roger-the-Crab), optionally
with a small rotational inertia about each mass so that a rigid-body simulator can
represent them. Joint angles are relative: ``q1`` from the base x axis to link 1,
``q2`` from link 1 to link 2, both counter-clockwise positive.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = [
    "TwoLinkArm",
    "mass_matrix",
    "velocity_terms",
    "forward_dynamics",
    "forward_kinematics",
    "elbow_position",
    "jacobian",
    "inverse_kinematics",
    "computed_torque",
    "pd_linearised_poles",
    "wrap_angle",
]


@dataclass(frozen=True)
class TwoLinkArm:
    """Parameters of a two-link arm with point masses at the link ends.

    Parameters
    ----------
    l1, l2 : float
        Link lengths in m.
    m1, m2 : float
        Point masses at the elbow and at the hand, in kg.
    i1, i2 : float, optional
        Rotational inertia of each mass about itself, in kg m^2 (zero for ideal point masses).

    Examples
    --------
    Roger's arm: 0.5 m links with 0.2 kg at the elbow and at the hand.

    >>> arm = TwoLinkArm(l1=0.5, l2=0.5, m1=0.2, m2=0.2)
    >>> arm.l1 + arm.l2, arm.i1
    (1.0, 0.0)
    """

    l1: float
    l2: float
    m1: float
    m2: float
    i1: float = 0.0
    i2: float = 0.0


def mass_matrix(arm, q):
    """Return the 2x2 inertia matrix ``M(q)`` of the arm.

    Parameters
    ----------
    arm : TwoLinkArm
        Arm parameters.
    q : array_like, shape (2,)
        Joint angles in rad.

    Returns
    -------
    numpy.ndarray, shape (2, 2)
        Symmetric positive-definite inertia matrix in kg m^2.

    Examples
    --------
    >>> arm = TwoLinkArm(0.5, 0.5, 0.2, 0.2)
    >>> mass_matrix(arm, [0.0, 0.0]).round(4)
    array([[0.25, 0.1 ],
           [0.1 , 0.05]])
    """
    c2 = np.cos(q[1])
    m22 = arm.l2**2 * arm.m2 + arm.i2
    m12 = m22 + arm.l1 * arm.l2 * arm.m2 * c2
    m11 = (arm.l2**2 * arm.m2 + 2 * arm.l1 * arm.l2 * arm.m2 * c2
           + arm.l1**2 * (arm.m1 + arm.m2) + arm.i1 + arm.i2)
    return np.array([[m11, m12], [m12, m22]])


def velocity_terms(arm, q, qd):
    """Return the Coriolis and centripetal torques ``V(q, qd)``.

    Parameters
    ----------
    arm : TwoLinkArm
        Arm parameters.
    q, qd : array_like, shape (2,)
        Joint angles [rad] and rates [rad/s].

    Returns
    -------
    numpy.ndarray, shape (2,)
        Torques in N m that appear on the left of ``M qdd + V = tau``.

    Examples
    --------
    >>> arm = TwoLinkArm(0.5, 0.5, 0.2, 0.2)
    >>> velocity_terms(arm, [0.0, np.pi / 2], [1.0, 0.0]).round(4)
    array([-0.  ,  0.05])
    """
    h = arm.m2 * arm.l1 * arm.l2 * np.sin(q[1])
    return np.array([-h * (qd[1] ** 2 + 2 * qd[0] * qd[1]), h * qd[0] ** 2])


def forward_dynamics(arm, q, qd, tau, hand_force=None):
    """Return the joint accelerations ``qdd = M^-1 (tau - V - J^T f)``.

    Parameters
    ----------
    arm : TwoLinkArm
        Arm parameters.
    q, qd : array_like, shape (2,)
        Joint angles [rad] and rates [rad/s].
    tau : array_like, shape (2,)
        Joint torques in N m.
    hand_force : array_like, shape (2,), optional
        Force in N that the hand exerts on the environment (so the environment pushes back).

    Returns
    -------
    numpy.ndarray, shape (2,)
        Joint accelerations in rad/s^2.

    Examples
    --------
    >>> arm = TwoLinkArm(0.5, 0.5, 0.2, 0.2)
    >>> forward_dynamics(arm, [0, 0], [0, 0], [0.25, 0.1]).round(6)
    array([1., 0.])
    """
    rhs = np.asarray(tau, dtype=float) - velocity_terms(arm, q, qd)
    if hand_force is not None:
        rhs = rhs - jacobian(arm, q).T @ np.asarray(hand_force, dtype=float)
    return np.linalg.solve(mass_matrix(arm, q), rhs)


def elbow_position(arm, q):
    """Return the elbow position in the shoulder frame.

    Parameters
    ----------
    arm : TwoLinkArm
        Arm parameters.
    q : array_like, shape (2,)
        Joint angles in rad.

    Returns
    -------
    numpy.ndarray, shape (2,)
        Elbow (x, y) in m.

    Examples
    --------
    >>> elbow_position(TwoLinkArm(0.5, 0.5, 0.2, 0.2), [np.pi / 2, 0.3]).round(6)
    array([0. , 0.5])
    """
    return arm.l1 * np.array([np.cos(q[0]), np.sin(q[0])])


def forward_kinematics(arm, q):
    """Return the hand position in the shoulder frame.

    Parameters
    ----------
    arm : TwoLinkArm
        Arm parameters.
    q : array_like, shape (2,)
        Joint angles in rad.

    Returns
    -------
    numpy.ndarray, shape (2,)
        Hand (x, y) in m.

    Examples
    --------
    >>> forward_kinematics(TwoLinkArm(0.5, 0.5, 0.2, 0.2), [0.0, np.pi / 2]).round(6)
    array([0.5, 0.5])
    """
    a = q[0] + q[1]
    return elbow_position(arm, q) + arm.l2 * np.array([np.cos(a), np.sin(a)])


def jacobian(arm, q):
    """Return the hand Jacobian ``d(x, y)/d(q1, q2)``.

    Parameters
    ----------
    arm : TwoLinkArm
        Arm parameters.
    q : array_like, shape (2,)
        Joint angles in rad.

    Returns
    -------
    numpy.ndarray, shape (2, 2)
        Jacobian in m/rad.

    Examples
    --------
    >>> jacobian(TwoLinkArm(0.5, 0.5, 0.2, 0.2), [np.pi / 2, 0.0]).round(6) + 0.0
    array([[-1. , -0.5],
           [ 0. ,  0. ]])
    """
    s1, c1 = np.sin(q[0]), np.cos(q[0])
    s12, c12 = np.sin(q[0] + q[1]), np.cos(q[0] + q[1])
    return np.array([[-arm.l1 * s1 - arm.l2 * s12, -arm.l2 * s12],
                     [arm.l1 * c1 + arm.l2 * c12, arm.l2 * c12]])


def inverse_kinematics(arm, x, y, elbow="down"):
    """Return the joint angles that put the hand at ``(x, y)``.

    The two solutions differ in the sign of the elbow angle: ``"down"`` takes
    ``q2 >= 0`` (the elbow lies clockwise of the shoulder-hand line), ``"up"`` takes
    ``q2 <= 0``. This is the usual textbook convention for a base at the origin.

    Parameters
    ----------
    arm : TwoLinkArm
        Arm parameters (only the lengths are used).
    x, y : float
        Hand position in the shoulder frame, in m.
    elbow : {"down", "up"}
        Which of the two solutions.

    Returns
    -------
    numpy.ndarray, shape (2,)
        Joint angles (q1, q2) in rad, each in [-pi, pi].

    Raises
    ------
    ValueError
        If the point lies outside the annulus the arm can reach, or ``elbow`` is unknown.

    Examples
    --------
    >>> arm = TwoLinkArm(0.5, 0.5, 0.2, 0.2)
    >>> q = inverse_kinematics(arm, 0.5, 0.5)
    >>> q.round(6)
    array([0.      , 1.570796])
    >>> forward_kinematics(arm, q).round(6)
    array([0.5, 0.5])
    """
    if elbow not in ("down", "up"):
        raise ValueError(f"elbow must be 'down' or 'up', got {elbow!r}")
    r2 = x * x + y * y
    c2 = (r2 - arm.l1**2 - arm.l2**2) / (2 * arm.l1 * arm.l2)
    if not -1.0 - 1e-12 <= c2 <= 1.0 + 1e-12:
        reach = (abs(arm.l1 - arm.l2), arm.l1 + arm.l2)
        raise ValueError(
            f"point ({x:.3f}, {y:.3f}) at distance {np.sqrt(r2):.3f} m is outside the reach "
            f"{reach[0]:.3f}..{reach[1]:.3f} m of the arm")
    c2 = min(1.0, max(-1.0, c2))
    s2 = np.sqrt(1.0 - c2 * c2)
    if elbow == "up":
        s2 = -s2
    q2 = np.arctan2(s2, c2)
    q1 = np.arctan2(y, x) - np.arctan2(arm.l2 * s2, arm.l1 + arm.l2 * c2)
    return np.array([wrap_angle(q1), q2])


def computed_torque(arm, q, qd, qdd_desired):
    """Return the linearising, decoupling torque ``tau = M(q) qdd_desired + V(q, qd)``.

    With this torque the arm obeys ``qdd = qdd_desired`` exactly, so a PD law for
    ``qdd_desired`` gives each joint the second-order response of a unit inertia.

    Parameters
    ----------
    arm : TwoLinkArm
        Arm parameters.
    q, qd : array_like, shape (2,)
        Joint angles [rad] and rates [rad/s].
    qdd_desired : array_like, shape (2,)
        The joint accelerations wanted, in rad/s^2.

    Returns
    -------
    numpy.ndarray, shape (2,)
        Joint torques in N m.

    Examples
    --------
    >>> arm = TwoLinkArm(0.5, 0.5, 0.2, 0.2)
    >>> q, qd, a = [0.3, 1.1], [0.5, -2.0], [1.0, -3.0]
    >>> tau = computed_torque(arm, q, qd, a)
    >>> np.allclose(forward_dynamics(arm, q, qd, tau), a)
    True
    """
    # M(q) qdd + V(q, qd) written out in scalars: the simulator calls this at every 1 ms step,
    # where building two small arrays and a matrix product costs four times the arithmetic.
    c2, s2 = math.cos(q[1]), math.sin(q[1])
    m22 = arm.l2**2 * arm.m2 + arm.i2
    m12 = m22 + arm.l1 * arm.l2 * arm.m2 * c2
    m11 = (arm.l2**2 * arm.m2 + 2 * arm.l1 * arm.l2 * arm.m2 * c2
           + arm.l1**2 * (arm.m1 + arm.m2) + arm.i1 + arm.i2)
    h = arm.m2 * arm.l1 * arm.l2 * s2
    a1, a2 = float(qdd_desired[0]), float(qdd_desired[1])
    w1, w2 = float(qd[0]), float(qd[1])
    return np.array([m11 * a1 + m12 * a2 - h * (w2 ** 2 + 2 * w1 * w2), m12 * a1 + m22 * a2 + h * w1 ** 2])


def pd_linearised_poles(arm, q, kp, kd):
    """Return the poles of independent-joint PD on the arm, linearised at the pose ``q`` at rest.

    About a pose at rest the velocity terms are of second order and drop out, so
    ``M(q) e'' + Kd e' + Kp e = 0`` with ``Kp = diag(kp)`` and ``Kd = diag(kd)``; the poles are the
    eigenvalues of ``[[0, I], [-M^-1 Kp, -M^-1 Kd]]``. They change with ``q`` because ``M`` does.

    Parameters
    ----------
    arm : TwoLinkArm
        Arm parameters.
    q : array_like, shape (2,)
        The pose [rad] (only the elbow angle matters).
    kp, kd : float or array_like, shape (2,)
        PD gains per joint, N m/rad and N m s/rad.

    Returns
    -------
    numpy.ndarray of complex, shape (4,)
        The closed-loop poles in 1/s, slowest decay (largest real part) first.

    Examples
    --------
    The folded arm (elbow at pi) has ``M = 0.05 I``: both joints follow ``0.05 s^2 + 4 s + 40``.

    >>> arm = TwoLinkArm(0.5, 0.5, 0.2, 0.2)
    >>> pd_linearised_poles(arm, [0.0, np.pi], 40.0, 4.0).real.round(3)
    array([-11.716, -11.716, -68.284, -68.284])
    """
    kp = np.broadcast_to(np.asarray(kp, dtype=float), (2,))
    kd = np.broadcast_to(np.asarray(kd, dtype=float), (2,))
    m_inv = np.linalg.inv(mass_matrix(arm, q))
    a = np.block([[np.zeros((2, 2)), np.eye(2)], [-m_inv @ np.diag(kp), -m_inv @ np.diag(kd)]])
    poles = np.linalg.eigvals(a).astype(complex)
    return poles[np.lexsort((poles.imag, -poles.real))]


def wrap_angle(angle):
    """Wrap an angle (or array of angles) to [-pi, pi).

    Parameters
    ----------
    angle : float or array_like
        Angle in rad.

    Returns
    -------
    float or numpy.ndarray
        The same direction, in [-pi, pi).

    Examples
    --------
    >>> round(float(wrap_angle(3 * np.pi / 2)), 6)
    -1.570796
    """
    if isinstance(angle, float):   # the simulator's per-step case (numpy floats too), without an array round trip
        return float((angle + math.pi) % (2 * math.pi) - math.pi)
    wrapped = (np.asarray(angle, dtype=float) + np.pi) % (2 * np.pi) - np.pi
    return float(wrapped) if wrapped.ndim == 0 else wrapped
