"""The finger's controllers: the tendon force law, the joint impedance law, their gains, :class:`FingerController`.

:func:`tendon_forces` gives tendon forces that produce a joint torque while every tendon keeps pulling.
"""
from __future__ import annotations

import dataclasses

import numpy as np

from course.models.tendon_finger.plant import (_NOMINAL_PRETENSION, TendonFinger, _diag, default_finger,
                                               positive_null_vector)  # noqa: F401 (examples)

__all__ = [
    "friction_compensation",
    "force_control_torque",
    "impedance_torque",
    "tendon_forces",
    "force_gains_for_bandwidth",
    "impedance_gains",
    "FingerController",
]


def friction_compensation(theta_dot, pulley, viscous, coulomb, velocity_scale=None):
    """Friction estimate ``b_hat`` of eq. 11.3, as a tendon-side force [N] that cancels motor friction.

    ``E b_hat = viscous * theta' + coulomb * sgn(theta')``; ``sgn`` is ``tanh(theta'/velocity_scale)``
    when a scale is given, else the sign function.

    Parameters
    ----------
    theta_dot : array_like
        Motor velocities [rad/s].
    pulley : array_like
        Motor pulley radii [m].
    viscous, coulomb : array_like
        Estimated viscous [N m s/rad] and Coulomb [N m] motor friction.
    velocity_scale : float, optional

    Returns
    -------
    numpy.ndarray
        Force-equivalent friction estimate [N].

    Examples
    --------
    >>> friction_compensation([2.0, -1.0], 0.005, 0.001, 0.01).round(6)
    array([ 2.4, -2.2])
    """
    w = np.asarray(theta_dot, float)
    sgn = np.sign(w) if velocity_scale is None else np.tanh(w / velocity_scale)
    return (np.asarray(viscous, float) * w + np.asarray(coulomb, float) * sgn) / np.asarray(pulley, float)


def force_control_torque(theta, theta_dot, theta_des, f_ff, pulley, Kp, Kd, b_hat=0.0, theta_dot_des=0.0):
    """Tendon force PD law (eq. 11.3): ``tau_m = E^T (f_ff + Kp (theta_des - theta) + Kd (theta'_des - theta') + b_hat)``.

    ``theta_des = E^-1 (phi^-1(f_des) + P q)`` is the motor position that would give the desired
    force; ``f_ff`` is the force feedforward (the desired force, or 0 to switch it off). With
    ``theta_dot_des = 0`` this is the thesis's law with pure motor damping.

    Parameters
    ----------
    theta, theta_dot, theta_des : array_like, shape (m,)
        Motor positions [rad], velocities [rad/s], desired positions [rad].
    f_ff : array_like, shape (m,)
        Feedforward tendon forces [N].
    pulley : array_like, shape (m,)
        Motor pulley radii (diagonal of ``E``) [m].
    Kp, Kd : array_like
        Diagonal gains, N/rad and N s/rad (scalars or length-m vectors).
    b_hat : array_like, optional
        Friction compensation as a force (:func:`friction_compensation`) [N].
    theta_dot_des : array_like, optional
        Desired motor velocities [rad/s].

    Returns
    -------
    numpy.ndarray, shape (m,)
        Motor torques [N m].

    Examples
    --------
    >>> force_control_torque([0.1], [0.0], [0.2], [10.0], [0.005], 100.0, 1.0).round(6)
    array([0.1])
    """
    r = np.asarray(pulley, float)
    inner = (np.asarray(f_ff, float) + np.asarray(Kp, float) * (np.asarray(theta_des, float) - np.asarray(theta, float))
             + np.asarray(Kd, float) * (np.asarray(theta_dot_des, float) - np.asarray(theta_dot, float))
             + np.asarray(b_hat, float))
    return r * inner


def impedance_torque(q, q_dot, q_des, Kp_imp, Kd_imp, q_dot_des=0.0, q_ddot_des=0.0, M=None,
                     coriolis=None, friction=0.0, gravity=0.0):
    """Joint impedance law (eq. 11.4, and 11.10 with velocity damping).

    ``tau = M q''_des + C q'_des + Kp_imp (q_des - q) + Kd_imp (q'_des - q') + b_hat + g``.

    Parameters
    ----------
    q, q_dot, q_des : array_like, shape (n,)
        Joint positions [rad], velocities [rad/s], desired positions [rad].
    Kp_imp, Kd_imp : array_like
        Stiffness [N m/rad] and damping [N m s/rad]: scalars, diagonals or n x n matrices.
    q_dot_des, q_ddot_des : array_like, optional
        Desired velocities and accelerations.
    M, coriolis : array_like, optional
        Link inertia and Coriolis matrix (n x n) for the feedforward terms.
    friction, gravity : array_like, optional
        Joint friction estimate and gravity torques [N m].

    Returns
    -------
    numpy.ndarray, shape (n,)
        Desired joint torques [N m].

    Examples
    --------
    >>> impedance_torque([0.1], [0.5], [0.0], 2.0, 0.1).round(6)
    array([-0.25])
    """
    q = np.atleast_1d(np.asarray(q, float))
    n = q.size
    Kp = _diag(Kp_imp, n, "Kp_imp")
    Kd = _diag(Kd_imp, n, "Kd_imp")
    e = np.broadcast_to(np.asarray(q_des, float), (n,)) - q
    ed = np.broadcast_to(np.asarray(q_dot_des, float), (n,)) - np.atleast_1d(np.asarray(q_dot, float))
    tau = Kp @ e + Kd @ ed + np.broadcast_to(np.asarray(friction, float), (n,)) + np.broadcast_to(np.asarray(gravity, float), (n,))
    if M is not None:
        tau = tau + _diag(M, n, "M") @ np.broadcast_to(np.asarray(q_ddot_des, float), (n,))
    if coriolis is not None:
        tau = tau + _diag(coriolis, n, "coriolis") @ np.broadcast_to(np.asarray(q_dot_des, float), (n,))
    return tau


def tendon_forces(tau, P, pretension, f_min=0.0):
    """Tendon forces for joint torques ``tau``: ``f = pinv(P^T) tau + alpha h``.

    ``h`` is :func:`positive_null_vector`; ``alpha = pretension`` unless a tendon would then carry
    less than ``f_min``, in which case ``alpha`` is raised just enough. ``P^T f = tau`` always.

    Parameters
    ----------
    tau : array_like, shape (n,)
        Joint torques [N m].
    P : array_like, shape (m, n)
        Coupling matrix [m/rad].
    pretension : float
        Null-space force scale [N].
    f_min : float, optional
        Smallest allowed tendon force [N].

    Returns
    -------
    numpy.ndarray, shape (m,)
        Tendon forces [N].

    Examples
    --------
    >>> tendon_forces([0.05], [[0.005], [-0.005]], 20.0).round(6)
    array([25., 15.])
    >>> tendon_forces([0.5], [[0.005], [-0.005]], 20.0).round(6)
    array([100.,   0.])
    """
    P = np.atleast_2d(np.asarray(P, float))
    tau = np.atleast_1d(np.asarray(tau, float))
    if tau.shape != (P.shape[1],):
        raise ValueError(f"expected {P.shape[1]} joint torques for P of shape {P.shape}, got shape {tau.shape}")
    f_p = np.linalg.pinv(P.T) @ tau
    h = positive_null_vector(P)
    alpha = max(float(pretension), float(np.max((f_min - f_p) / h)))
    return f_p + alpha * h


def force_gains_for_bandwidth(finger, omega, zeta=0.7, pretension=_NOMINAL_PRETENSION):
    """Force PD gains that place each tendon's force loop (link held) at ``omega`` rad/s, damping ``zeta``.

    From ``B s^2 + r Kd s + r (r phi' + Kp) = 0``.

    Parameters
    ----------
    finger : TendonFinger
        The finger.
    omega : float
        Wanted natural frequency of each force loop [rad/s].
    zeta : float, optional
        Wanted damping ratio.
    pretension : float, optional
        Pretension [N] at which the tendon stiffness ``phi'`` is evaluated.

    Returns
    -------
    (numpy.ndarray, numpy.ndarray)
        ``Kp`` [N/rad] and ``Kd`` (N s/rad), one per tendon.

    Raises
    ------
    ValueError
        If ``omega`` is so low that ``Kp`` would not be positive (the tendon alone is already faster).

    Examples
    --------
    >>> Kp, Kd = force_gains_for_bandwidth(default_finger(), 300.0)
    >>> bool(Kp[0] > 0 and Kd[0] > 0)
    True
    """
    r = finger.pulley
    kt = finger.tendon.stiffness_at_force(pretension * positive_null_vector(finger.P))
    Kp = (finger.motor_inertia * omega**2 - r**2 * kt) / r
    Kd = 2 * zeta * omega * finger.motor_inertia / r
    if np.any(Kp <= 0):
        raise ValueError(f"omega={omega} rad/s is below the tendon's own frequency; Kp would be {Kp}")
    return Kp, Kd


def impedance_gains(finger, stiffness, zeta=0.3):
    """Impedance damping for a stiffness: ``Kd_imp = 2 zeta sqrt(Kp_imp M)`` (single joint).

    Parameters
    ----------
    finger : TendonFinger
        A single-joint finger (its link inertia is used).
    stiffness : float
        Wanted joint stiffness ``Kp_imp`` [N m/rad].
    zeta : float, optional
        Wanted damping ratio of the link.

    Returns
    -------
    (float, float)
        ``Kp_imp`` [N m/rad] and ``Kd_imp`` [N m s/rad].

    Examples
    --------
    >>> Kp, Kd = impedance_gains(default_finger(), 1e-3)
    >>> round(Kd, 9)
    1.2e-05
    """
    return float(stiffness), float(2 * zeta * np.sqrt(stiffness * finger.link_inertia[0, 0]))


@dataclasses.dataclass
class FingerController:
    """Tendon force controller under a joint impedance controller (the two-time-scale scheme).

    Parameters
    ----------
    finger : TendonFinger
    Kp, Kd : array_like, shape (m,)
        Tendon force PD gains (N/rad, N s/rad).
    Kp_imp, Kd_imp : array_like
        Joint impedance [N m/rad, N m s/rad].
    pretension : float
        Null-space force [N] (sets the mechanical stiffness).
    feedforward : bool
        Add the desired force to the motor command.
    friction_compensation : bool
        Add the friction estimate (the finger's own friction: a perfect estimate).
    relative_damping : bool
        Damp ``theta' - E^-1 P q'`` (the motor motion that keeps the stretch constant) instead of
        ``theta'`` alone; with a moving link the pure motor damping of eq. 11.3 also brakes the link.
    torque_limit : float, optional
        Motor torque saturation [N m].

    Examples
    --------
    At rest on its target the cascade asks each tendon for the pretension, and each motor
    holds it with ``r f`` (friction compensation is zero at rest):

    >>> fg = default_finger()
    >>> ctrl = FingerController(fg, *force_gains_for_bandwidth(fg, 300.0))
    >>> x0 = ctrl.equilibrium()
    >>> ctrl.desired_forces(x0, 0.0).round(9), ctrl.motor_torque_for_position(x0, 0.0).round(9)
    (array([20., 20.]), array([0.1, 0.1]))
    """

    finger: TendonFinger
    Kp: np.ndarray
    Kd: np.ndarray
    Kp_imp: object = 1e-3
    Kd_imp: object = 1.2e-5
    pretension: float = _NOMINAL_PRETENSION
    feedforward: bool = True
    friction_compensation: bool = True
    relative_damping: bool = True
    torque_limit: float | None = None

    def motor_torque_for_forces(self, x, f_des):
        """Motor torques that drive the tendon forces to ``f_des`` (state ``x = [theta, q, theta', q']``).

        Parameters
        ----------
        x : array_like, shape (2(m+n),)
            State ``[theta, q, theta', q']``.
        f_des : array_like, shape (m,)
            Wanted tendon forces [N].

        Returns
        -------
        numpy.ndarray, shape (m,)
            Motor torques [N m] (clipped to ``torque_limit`` when one is set).

        Examples
        --------
        >>> fg = default_finger()
        >>> ctrl = FingerController(fg, *force_gains_for_bandwidth(fg, 300.0), torque_limit=0.05)
        >>> ctrl.motor_torque_for_forces(ctrl.equilibrium(), [20.0, 20.0])
        array([0.05, 0.05])
        """
        fg = self.finger
        m, n = fg.m, fg.n
        theta, q, theta_dot, q_dot = x[:m], x[m:m + n], x[m + n:2 * m + n], x[2 * m + n:]
        f_des = np.asarray(f_des, float)
        theta_des = fg.motor_positions_for_forces(f_des, q)
        theta_dot_des = fg.P @ q_dot / fg.pulley if self.relative_damping else 0.0
        b_hat = (friction_compensation(theta_dot, fg.pulley, fg.motor_viscous, fg.motor_coulomb, fg.coulomb_velocity)
                 if self.friction_compensation else 0.0)
        tau = force_control_torque(theta, theta_dot, theta_des, f_des if self.feedforward else 0.0 * f_des,
                                   fg.pulley, self.Kp, self.Kd, b_hat, theta_dot_des)
        if self.torque_limit is not None:
            tau = np.clip(tau, -self.torque_limit, self.torque_limit)
        return tau

    def desired_forces(self, x, q_des):
        """Tendon forces asked by the impedance law for the joint target ``q_des``.

        Parameters
        ----------
        x : array_like, shape (2(m+n),)
            State ``[theta, q, theta', q']``.
        q_des : float or array_like, shape (n,)
            Joint target [rad].

        Returns
        -------
        numpy.ndarray, shape (m,)
            Tendon forces, N: the impedance torque spread by :func:`tendon_forces` on top of the pretension.

        Examples
        --------
        A target 0.1 rad away asks ``Kp_imp 0.1 = 1e-4`` N m, i.e. +-0.01 N on the two 5 mm pulleys:

        >>> fg = default_finger()
        >>> ctrl = FingerController(fg, *force_gains_for_bandwidth(fg, 300.0), Kp_imp=1e-3)
        >>> ctrl.desired_forces(ctrl.equilibrium(), 0.1).round(9)
        array([20.01, 19.99])
        """
        fg = self.finger
        m, n = fg.m, fg.n
        tau = impedance_torque(x[m:m + n], x[2 * m + n:], q_des, self.Kp_imp, self.Kd_imp)
        return tendon_forces(tau, fg.P, self.pretension)

    def motor_torque_for_position(self, x, q_des):
        """Motor torques of the full cascade: impedance -> tendon forces -> force control.

        Parameters
        ----------
        x : array_like, shape (2(m+n),)
            State ``[theta, q, theta', q']``.
        q_des : float or array_like, shape (n,)
            Joint target [rad].

        Returns
        -------
        numpy.ndarray, shape (m,)
            Motor torques [N m].

        Examples
        --------
        >>> fg = default_finger()
        >>> ctrl = FingerController(fg, *force_gains_for_bandwidth(fg, 300.0))
        >>> x0 = ctrl.equilibrium()
        >>> bool(np.allclose(ctrl.motor_torque_for_position(x0, 0.1),
        ...                  ctrl.motor_torque_for_forces(x0, ctrl.desired_forces(x0, 0.1))))
        True
        """
        return self.motor_torque_for_forces(x, self.desired_forces(x, q_des))

    def equilibrium(self, q0=0.0):
        """State at rest with the joints at ``q0`` and the tendons at the pretension.

        Parameters
        ----------
        q0 : float or array_like, shape (n,), optional
            Joint positions [rad].

        Returns
        -------
        numpy.ndarray, shape (2(m+n),)
            ``[theta, q, theta', q']`` with the motor positions of :meth:`TendonFinger.motor_positions_for_forces`
            and zero velocities.

        Examples
        --------
        >>> fg = default_finger()
        >>> ctrl = FingerController(fg, *force_gains_for_bandwidth(fg, 300.0))
        >>> x0 = ctrl.equilibrium(0.2)
        >>> x0.shape, float(x0[2]), fg.tendon_force(x0[:2], x0[2:3]).round(9)
        ((6,), 0.2, array([20., 20.]))
        """
        fg = self.finger
        q0 = np.broadcast_to(np.asarray(q0, float), (fg.n,))
        f0 = self.pretension * positive_null_vector(fg.P)
        return np.concatenate([fg.motor_positions_for_forces(f0, q0), q0, np.zeros(fg.m + fg.n)])
