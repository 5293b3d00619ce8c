"""Tendon-driven finger: motors pull elastic tendons that turn the joints (two-time-scale control).

Model
-----
``m`` motors (positions ``theta``, diagonal inertia ``B``, pulley radii ``E = diag(r)``) pull ``m``
tendons that wrap ``n`` joints (positions ``q``, link inertia ``M``). A tendon's stretch is the
length the motor has wound up minus the length the joints have paid out::

    s   = E theta - P q            (P: m x n coupling matrix, metres per radian)
    f_t = phi(s)                   (tendon force, strictly increasing in s)

    B theta'' = -E^T f_t + tau_m + b_m(theta')           (motor side; b_m is the friction torque
                                                          acting on the motor, so theta'^T b_m <= 0)
    M q''     + C q' + g + b_q(q') = P^T f_t + tau_ext    (link side; b_q = D_q q' resists motion)

so ``P^T`` maps tendon forces to joint torques and ``P`` maps joint motion to tendon travel: ``P``
must be ``m x n`` (the thesis states ``n x m``; see :mod:`course.examples.tendon`). The default
finger has one joint (``C = 0`` and ``g = 0``: the finger moves in a horizontal plane) and two
antagonistic tendons.

Tendon law
----------
:class:`ExponentialTendon`: ``phi(s) = k0 s_c (exp(s / s_c) - 1)``. Its stiffness
``phi'(s) = k0 + phi(s) / s_c`` grows linearly with the force, which is how a pretension sets the
mechanical stiffness of an antagonistic joint.

Controllers
-----------
* :func:`force_control_torque`: the tendon force PD law with force feedforward and friction
  compensation (thesis eq. 11.3, with the desired force as the feedforward; see the errata).
* :func:`impedance_torque`: the joint impedance law (eq. 11.4/11.10, with velocity damping).
* :func:`tendon_forces`: tendon forces that produce a joint torque, from the pseudo-inverse of
  ``P^T`` plus a pretension along a positive null-space direction, so every tendon keeps pulling.

Stability
---------
* Singular perturbation: :func:`boundary_layer_poles` (force loop, link frozen),
  :func:`reduced_poles` (link loop with ideal tendon forces), :func:`time_scale_ratio`, and the
  full linearised loop :func:`closed_loop_matrix` with :func:`slow_pole_error`, and the kit's one
  definition of the test, :func:`singular_perturbation_test` (from arrays, as lab 5 part D writes it) and
  :func:`singular_perturbation_holds` (from a controller): speed ratio >= :data:`SP_MIN_RATIO`, slow-pole
  error <= :data:`SP_MAX_ERROR`, and a stable sampled loop with the control delay
  (:func:`sampled_spectral_radius`).
* Cascade: :func:`cascade_W`, :func:`schur_condition`, :func:`cascade_G`, :func:`cascade_system`,
  :func:`cascade_lyapunov`.

Simulation: :func:`simulate` (scipy ``solve_ivp``, sample-and-hold control with a delay).
"""
from __future__ import annotations

import dataclasses
import functools
import types

import numpy as np
import scipy.integrate
import scipy.linalg
import scipy.optimize

from course.models.flexible_joint import STIFFNESS_RANGE, TABLE_12_1

__all__ = [
    "PARAMETERS",
    "CONTROL_DELAY",
    "ExponentialTendon",
    "TendonFinger",
    "default_finger",
    "pretension_for_joint_stiffness",
    "friction_compensation",
    "force_control_torque",
    "impedance_torque",
    "positive_null_vector",
    "tendon_forces",
    "force_gains_for_bandwidth",
    "impedance_gains",
    "FingerController",
    "closed_loop_matrix",
    "boundary_layer_poles",
    "reduced_poles",
    "time_scale_ratio",
    "slow_pole_error",
    "singular_perturbation_holds",
    "singular_perturbation_test",
    "SP_MIN_RATIO",
    "SP_MAX_ERROR",
    "link_damping_ratio",
    "force_lyapunov",
    "impedance_lyapunov",
    "force_error_matrix",
    "cascade_W",
    "printed_W",
    "schur_condition",
    "cascade_G",
    "cascade_system",
    "cascade_lyapunov",
    "simulate",
    "frequency_response",
    "sine_gain",
    "sampled_spectral_radius",
    "fastest_stable_force_loop",
]

#: Control delay of the thesis's finger (sec. 11.2), seconds.
CONTROL_DELAY = 333e-6

#: Smallest time-scale ratio ``1/epsilon`` at which the two-time-scale picture is trusted (chapter 8, lab 5).
SP_MIN_RATIO = 5.0
#: Largest relative slow-pole error at which the reduced model is trusted (chapter 8, lab 5).
SP_MAX_ERROR = 0.2

_R = 5e-3                       # pulley radius (motor and joint), m -- assumed
_NOMINAL_PRETENSION = 20.0      # N -- assumed; at it the joint stiffness is Table 12.1's k
_S_C = 2e-3                     # stiffening length of the tendon law, m -- assumed

_LINK_VISCOUS = 2e-5            # Nm s/rad -- assumed, see _LINK_VISCOUS_NOTE


def link_damping_ratio(d_q, stiffness, inertia=TABLE_12_1["m"]):
    """Damping ratio ``d_q / (2 sqrt(k M))`` of a link of inertia ``M`` on a spring ``k`` with viscous friction ``d_q``.

    Parameters
    ----------
    d_q : float
        Joint viscous friction, Nm s/rad.
    stiffness : float
        Spring (mechanical or impedance) stiffness, Nm/rad.
    inertia : float, optional
        Link inertia, kg m^2 (Table 12.1's ``m`` by default).

    Returns
    -------
    float

    Examples
    --------
    >>> round(link_damping_ratio(1.2e-3, 4e-3), 3)
    15.0
    """
    return float(d_q / (2.0 * np.sqrt(stiffness * inertia)))


# Why the finger's joint friction is not Table 12.1's (computed, so the numbers cannot drift from the values).
_LINK_VISCOUS_NOTE = (
    f"assumed; Table 12.1's d_q = {TABLE_12_1['d_q']:g} gives this light link a damping ratio of "
    f"{link_damping_ratio(TABLE_12_1['d_q'], TABLE_12_1['k']):.2f} on the {TABLE_12_1['k']:g} Nm/rad spring and "
    f"{link_damping_ratio(TABLE_12_1['d_q'], 4e-3):.0f} on a 4e-3 Nm/rad impedance, so no impedance could be felt; "
    f"{_LINK_VISCOUS:g} gives {link_damping_ratio(_LINK_VISCOUS, TABLE_12_1['k']):.3f} on the spring. "
    "Chapters 9-10's flexible joint keeps Table 12.1's value: a different joint")

#: Every parameter of :func:`default_finger`, with its value, unit and where it comes from.
PARAMETERS = {
    "motor_inertia": (TABLE_12_1["b"], "kg m^2", "Table 12.1 (b)"),
    "link_inertia": (TABLE_12_1["m"], "kg m^2", "Table 12.1 (m)"),
    "joint_stiffness_nominal": (TABLE_12_1["k"], "Nm/rad", "Table 12.1 (k), reached at the nominal pretension"),
    "motor_viscous": (TABLE_12_1["d_theta"], "Nm s/rad", "Table 12.1 (d_theta)"),
    "stiffness_range": (STIFFNESS_RANGE, "Nm/rad", "Fig. 12.3/12.4 range of adjustable stiffness"),
    "pulley_radius": (_R, "m", "assumed (motor and joint pulleys alike)"),
    "nominal_pretension": (_NOMINAL_PRETENSION, "N", "assumed"),
    "stiffening_length": (_S_C, "m", "assumed (tendon law phi' = k0 + phi/s_c)"),
    "motor_coulomb": (0.02, "Nm", "assumed"),
    "coulomb_velocity": (0.05, "rad/s", "assumed (tanh smoothing of the Coulomb friction)"),
    "link_viscous": (_LINK_VISCOUS, "Nm s/rad", _LINK_VISCOUS_NOTE),
    "control_delay": (CONTROL_DELAY, "s", "sec. 11.2"),
    "sample_time": (CONTROL_DELAY, "s", "assumed: one sample of delay at a 3 kHz rate"),
}


@dataclasses.dataclass(frozen=True)
class ExponentialTendon:
    """Tendon force law ``phi(s) = k0 s_c (exp(s/s_c) - 1)``, strictly increasing in the stretch.

    Parameters
    ----------
    k0 : float
        Stiffness at zero stretch, N/m (> 0).
    s_c : float
        Stiffening length, m (> 0): the stiffness is ``k0 + f / s_c``.

    Examples
    --------
    >>> law = ExponentialTendon(k0=2000.0, s_c=2e-3)
    >>> round(float(law.stiffness_at_force(10.0)), 6)
    7000.0
    >>> round(float(law.force(law.stretch(10.0))), 9)
    10.0
    """

    k0: float
    s_c: float

    def __post_init__(self):
        if not (self.k0 > 0 and self.s_c > 0):
            raise ValueError(f"expected k0 > 0 and s_c > 0, got k0={self.k0}, s_c={self.s_c}")

    def force(self, s):
        """Tendon force (N) at stretch ``s`` (m).

        Parameters
        ----------
        s : float or array_like
            Stretch in m. The law continues below zero stretch with a negative force that
            approaches ``-k0 s_c``.

        Returns
        -------
        numpy.ndarray
            Force in N, same shape as ``s``.

        Examples
        --------
        >>> law = ExponentialTendon(k0=2000.0, s_c=2e-3)
        >>> float(law.force(0.0)), bool(np.isclose(law.force(2e-3), 2000.0 * 2e-3 * (np.e - 1)))
        (0.0, True)
        """
        return self.k0 * self.s_c * np.expm1(np.asarray(s, dtype=float) / self.s_c)

    def stiffness(self, s):
        """``d phi / d s`` (N/m) at stretch ``s``.

        Parameters
        ----------
        s : float or array_like
            Stretch in m.

        Returns
        -------
        numpy.ndarray
            ``k0 exp(s / s_c)`` in N/m, same shape as ``s``.

        Examples
        --------
        >>> law = ExponentialTendon(k0=2000.0, s_c=2e-3)
        >>> float(law.stiffness(0.0)), bool(np.isclose(law.stiffness(1e-3), law.stiffness_at_force(law.force(1e-3))))
        (2000.0, True)
        """
        return self.k0 * np.exp(np.asarray(s, dtype=float) / self.s_c)

    def stiffness_at_force(self, f):
        """Stiffness (N/m) of a tendon carrying force ``f``.

        Parameters
        ----------
        f : float or array_like
            Tendon force in N.

        Returns
        -------
        numpy.ndarray
            ``k0 + f / s_c`` in N/m: the stiffness grows linearly with the force.

        Examples
        --------
        >>> ExponentialTendon(k0=2000.0, s_c=2e-3).stiffness_at_force([0.0, 10.0])
        array([2000., 7000.])
        """
        return self.k0 + np.asarray(f, dtype=float) / self.s_c

    def stretch(self, f):
        """Inverse law: the stretch (m) that gives force ``f`` (needs ``f > -k0 s_c``).

        Parameters
        ----------
        f : float or array_like
            Tendon force in N, ``> -k0 s_c``.

        Returns
        -------
        numpy.ndarray
            ``s_c log(1 + f / (k0 s_c))`` in m.

        Raises
        ------
        ValueError
            If a force is at or below ``-k0 s_c`` (no stretch gives it).

        Examples
        --------
        >>> law = ExponentialTendon(k0=2000.0, s_c=2e-3)
        >>> float(law.stretch(0.0)), bool(np.isclose(law.force(law.stretch(25.0)), 25.0))
        (0.0, True)
        """
        f = np.asarray(f, dtype=float)
        if np.any(f <= -self.k0 * self.s_c):
            raise ValueError(f"expected forces above {-self.k0 * self.s_c} N, got {f}")
        return self.s_c * np.log1p(f / (self.k0 * self.s_c))

    def energy(self, s):
        """Elastic energy ``int_0^s phi`` (J) stored at stretch ``s``.

        Parameters
        ----------
        s : float or array_like
            Stretch in m.

        Returns
        -------
        numpy.ndarray
            Stored energy in J, the integral of :meth:`force` from 0 to ``s``.

        Examples
        --------
        The closed form agrees with numerical quadrature of the force:

        >>> from scipy.integrate import quad
        >>> law = ExponentialTendon(k0=2000.0, s_c=2e-3)
        >>> bool(np.isclose(law.energy(1e-3), quad(law.force, 0.0, 1e-3)[0]))
        True
        """
        s = np.asarray(s, dtype=float)
        return self.k0 * self.s_c * (self.s_c * np.expm1(s / self.s_c) - s)


def _diag(v, size, what):
    a = np.asarray(v, dtype=float)
    if a.ndim == 0:
        return np.eye(size) * float(a)
    if a.ndim == 1:
        if a.shape != (size,):
            raise ValueError(f"expected {what} with {size} entries, got shape {a.shape}")
        return np.diag(a)
    if a.shape != (size, size):
        raise ValueError(f"expected {what} as a {size}x{size} matrix, got shape {a.shape}")
    return a


@dataclasses.dataclass(frozen=True)
class TendonFinger:
    """A finger with ``m`` tendons and ``n`` joints (see the module docstring for the equations).

    Parameters
    ----------
    motor_inertia : array_like, shape (m,)
        Diagonal of ``B``, kg m^2.
    link_inertia : array_like, shape (n, n)
        ``M`` (constant: a single joint, or small motions), kg m^2.
    pulley : array_like, shape (m,)
        Motor pulley radii (diagonal of ``E``), m.
    coupling : array_like, shape (m, n)
        ``P``: tendon travel per joint radian, m/rad.
    tendon : ExponentialTendon
        The force law, the same for every tendon.
    motor_viscous, motor_coulomb : array_like, shape (m,)
        Motor friction: ``b_m = -(d theta' + c tanh(theta' / v))``, Nm s/rad and Nm.
    coulomb_velocity : float
        ``v`` of the tanh smoothing, rad/s.
    link_viscous : array_like, shape (n,)
        Joint viscous friction ``D_q``, Nm s/rad.

    Examples
    --------
    The kit's finger (:func:`default_finger`): two antagonistic tendons on one joint.

    >>> fg = default_finger()
    >>> fg.m, fg.n, fg.P.ravel().tolist()
    (2, 1, [0.005, -0.005])
    """

    motor_inertia: np.ndarray
    link_inertia: np.ndarray
    pulley: np.ndarray
    coupling: np.ndarray
    tendon: ExponentialTendon
    motor_viscous: np.ndarray
    motor_coulomb: np.ndarray
    coulomb_velocity: float
    link_viscous: np.ndarray

    def __post_init__(self):
        P = np.atleast_2d(np.asarray(self.coupling, dtype=float))
        m, n = P.shape
        object.__setattr__(self, "coupling", P)
        for name in ("motor_inertia", "pulley", "motor_viscous", "motor_coulomb"):
            v = np.broadcast_to(np.asarray(getattr(self, name), dtype=float), (m,)).copy()
            object.__setattr__(self, name, v)
        object.__setattr__(self, "link_inertia", _diag(self.link_inertia, n, "link_inertia"))
        object.__setattr__(self, "link_viscous", np.broadcast_to(np.asarray(self.link_viscous, float), (n,)).copy())

    @property
    def m(self):
        """Number of tendons (and motors)."""
        return self.coupling.shape[0]

    @property
    def n(self):
        """Number of joints."""
        return self.coupling.shape[1]

    @property
    def B(self):
        """Motor inertia matrix."""
        return np.diag(self.motor_inertia)

    @property
    def E(self):
        """Diagonal matrix of motor pulley radii."""
        return np.diag(self.pulley)

    @property
    def P(self):
        """Coupling matrix (m x n)."""
        return self.coupling

    def stretch(self, theta, q):
        """Tendon stretches ``E theta - P q`` (m).

        Parameters
        ----------
        theta : array_like, shape (m,)
            Motor positions, rad.
        q : array_like, shape (n,)
            Joint positions, rad.

        Returns
        -------
        numpy.ndarray, shape (m,)
            Stretch of each tendon, m.

        Examples
        --------
        Turning the joint by 0.01 rad with both motors at 0.01 rad relaxes one tendon and
        stretches the other by ``2 r 0.01 = 1e-4`` m:

        >>> bool(np.allclose(default_finger().stretch([0.01, 0.01], [0.01]), [0.0, 1e-4]))
        True
        """
        return self.pulley * np.asarray(theta, float) - self.coupling @ np.atleast_1d(np.asarray(q, float))

    def tendon_force(self, theta, q):
        """Tendon forces ``phi(E theta - P q)`` (N).

        Parameters
        ----------
        theta : array_like, shape (m,)
            Motor positions, rad.
        q : array_like, shape (n,)
            Joint positions, rad.

        Returns
        -------
        numpy.ndarray, shape (m,)
            Force in each tendon, N.

        Examples
        --------
        >>> fg = default_finger()
        >>> theta = fg.motor_positions_for_forces([20.0, 30.0], [0.1])
        >>> fg.tendon_force(theta, [0.1]).round(9)
        array([20., 30.])
        """
        return self.tendon.force(self.stretch(theta, q))

    def motor_friction(self, theta_dot):
        """Friction torque acting on the motors (opposes the motion), Nm.

        Parameters
        ----------
        theta_dot : array_like, shape (m,)
            Motor velocities, rad/s.

        Returns
        -------
        numpy.ndarray, shape (m,)
            ``-(d theta' + c tanh(theta' / v))`` for each motor, Nm.

        Examples
        --------
        >>> fg = default_finger()
        >>> w = np.array([1.0, -1.0])
        >>> bool(np.all(fg.motor_friction(w) * w < 0)), bool(np.all(fg.motor_friction([0.0, 0.0]) == 0))
        (True, True)
        """
        w = np.asarray(theta_dot, float)
        return -(self.motor_viscous * w + self.motor_coulomb * np.tanh(w / self.coulomb_velocity))

    def motor_positions_for_forces(self, f, q):
        """Motor positions at which the tendons carry forces ``f`` with the joints at ``q``.

        Parameters
        ----------
        f : array_like, shape (m,)
            Wanted tendon forces, N (each above ``-k0 s_c``).
        q : array_like, shape (n,)
            Joint positions, rad.

        Returns
        -------
        numpy.ndarray, shape (m,)
            Motor positions ``E^-1 (phi^-1(f) + P q)``, rad.

        Examples
        --------
        With no force the tendons are just taut, so the motors follow the joint through the pulleys:

        >>> default_finger().motor_positions_for_forces([0.0, 0.0], [0.2]).round(12)
        array([ 0.2, -0.2])
        """
        return (self.tendon.stretch(f) + self.coupling @ np.atleast_1d(np.asarray(q, float))) / self.pulley

    def joint_stiffness(self, f):
        """Mechanical joint stiffness ``P^T diag(phi') P`` (Nm/rad) with tendon forces ``f``, motors held.

        Parameters
        ----------
        f : float or array_like, shape (m,)
            Tendon forces, N (a scalar means the same force in every tendon).

        Returns
        -------
        numpy.ndarray, shape (n, n)
            Joint stiffness, Nm/rad.

        Examples
        --------
        Two tendons at 40 N on 5 mm pulleys: ``2 r^2 (k0 + f / s_c)`` with ``k0 = 2100`` N/m, ``s_c = 2`` mm:

        >>> fg = default_finger()
        >>> bool(np.isclose(fg.joint_stiffness(40.0)[0, 0], 2 * 0.005**2 * (2100.0 + 40.0 / 2e-3)))
        True
        """
        Kt = np.diag(np.broadcast_to(self.tendon.stiffness_at_force(f), (self.m,)))
        return self.coupling.T @ Kt @ self.coupling

    def accelerations(self, theta, q, theta_dot, q_dot, tau_m, tau_ext=0.0):
        """Return ``(theta'', q'')`` of eqs. 11.1-11.2 for motor torques ``tau_m``.

        Parameters
        ----------
        theta, q : array_like
            Motor (shape (m,)) and joint (shape (n,)) positions, rad.
        theta_dot, q_dot : array_like
            Motor and joint velocities, rad/s.
        tau_m : array_like, shape (m,)
            Motor torques, Nm.
        tau_ext : float or array_like, shape (n,), optional
            External torque on the joints, Nm.

        Returns
        -------
        theta_ddot : numpy.ndarray, shape (m,)
            Motor accelerations, rad/s^2.
        q_ddot : numpy.ndarray, shape (n,)
            Joint accelerations, rad/s^2.

        Examples
        --------
        Holding both tendons at 20 N takes a motor torque ``r f`` each, and the joint stays put:

        >>> fg = default_finger()
        >>> theta = fg.motor_positions_for_forces([20.0, 20.0], [0.0])
        >>> theta_dd, q_dd = fg.accelerations(theta, [0.0], [0.0, 0.0], [0.0], fg.pulley * 20.0)
        >>> bool(np.abs(theta_dd).max() < 1e-6), bool(abs(q_dd[0]) < 1e-6)
        (True, True)
        """
        f = self.tendon_force(theta, q)
        theta_dd = (-self.pulley * f + np.asarray(tau_m, float) + self.motor_friction(theta_dot)) / self.motor_inertia
        rhs = self.coupling.T @ f + np.atleast_1d(tau_ext) - self.link_viscous * np.atleast_1d(q_dot)
        return theta_dd, np.linalg.solve(self.link_inertia, rhs)


def default_finger():
    """The kit's one-joint, two-tendon finger (values and sources in :data:`PARAMETERS`).

    The tendon law's ``k0`` is derived so that, at the nominal pretension of 20 N, the joint
    stiffness ``2 r^2 phi'`` equals Table 12.1's ``k = 0.605`` Nm/rad.

    The pretension is a controller setting (:class:`FingerController`), not part of the finger.

    Returns
    -------
    TendonFinger

    Examples
    --------
    >>> finger = default_finger()
    >>> finger.P.shape
    (2, 1)
    >>> round(float(finger.joint_stiffness(20.0)[0, 0]), 6)
    0.605
    """
    k_tendon = TABLE_12_1["k"] / (2 * _R**2)
    law = ExponentialTendon(k0=k_tendon - _NOMINAL_PRETENSION / _S_C, s_c=_S_C)
    return TendonFinger(
        motor_inertia=[TABLE_12_1["b"]] * 2,
        link_inertia=[[TABLE_12_1["m"]]],
        pulley=[_R, _R],
        coupling=[[_R], [-_R]],
        tendon=law,
        motor_viscous=[TABLE_12_1["d_theta"]] * 2,
        motor_coulomb=[PARAMETERS["motor_coulomb"][0]] * 2,
        coulomb_velocity=PARAMETERS["coulomb_velocity"][0],
        link_viscous=[PARAMETERS["link_viscous"][0]],
    )


def pretension_for_joint_stiffness(finger, k_joint):
    """Pretension (N, equal in every tendon) that gives the joint stiffness ``k_joint`` (single joint).

    Parameters
    ----------
    finger : TendonFinger
        A single-joint finger.
    k_joint : float
        Wanted joint stiffness, Nm/rad.

    Returns
    -------
    float
        The pretension scale ``alpha`` in N: the tendon forces are ``alpha h`` with ``h`` from
        :func:`positive_null_vector`.

    Raises
    ------
    ValueError
        If the finger has more than one joint.

    Examples
    --------
    >>> round(float(pretension_for_joint_stiffness(default_finger(), 0.605)), 9)
    20.0
    """
    if finger.n != 1:
        raise ValueError(f"expected a single-joint finger, got n={finger.n}")
    h = positive_null_vector(finger.P)
    # joint stiffness is linear in the pretension alpha: sum_i P_i^2 (k0 + alpha h_i / s_c)
    p2 = finger.P[:, 0] ** 2
    law = finger.tendon
    return (k_joint - law.k0 * p2.sum()) * law.s_c / (p2 @ h)


def friction_compensation(theta_dot, pulley, viscous, coulomb, velocity_scale=None):
    """Friction estimate ``b_hat`` of eq. 11.3, as a tendon-side force (N) that cancels motor friction.

    ``E b_hat = viscous * theta' + coulomb * sgn(theta')``; ``sgn`` is ``tanh(theta'/velocity_scale)``
    when a scale is given, else the sign function.

    Parameters
    ----------
    theta_dot : array_like
        Motor velocities, rad/s.
    pulley : array_like
        Motor pulley radii, m.
    viscous, coulomb : array_like
        Estimated viscous (Nm s/rad) and Coulomb (Nm) motor friction.
    velocity_scale : float, optional

    Returns
    -------
    numpy.ndarray
        Force-equivalent friction estimate, N.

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
        Motor positions (rad), velocities (rad/s), desired positions (rad).
    f_ff : array_like, shape (m,)
        Feedforward tendon forces, N.
    pulley : array_like, shape (m,)
        Motor pulley radii (diagonal of ``E``), m.
    Kp, Kd : array_like
        Diagonal gains, N/rad and N s/rad (scalars or length-m vectors).
    b_hat : array_like, optional
        Friction compensation as a force (:func:`friction_compensation`), N.
    theta_dot_des : array_like, optional
        Desired motor velocities, rad/s.

    Returns
    -------
    numpy.ndarray, shape (m,)
        Motor torques, Nm.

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
        Joint positions (rad), velocities (rad/s), desired positions (rad).
    Kp_imp, Kd_imp : array_like
        Stiffness (Nm/rad) and damping (Nm s/rad): scalars, diagonals or n x n matrices.
    q_dot_des, q_ddot_des : array_like, optional
        Desired velocities and accelerations.
    M, coriolis : array_like, optional
        Link inertia and Coriolis matrix (n x n) for the feedforward terms.
    friction, gravity : array_like, optional
        Joint friction estimate and gravity torques, Nm.

    Returns
    -------
    numpy.ndarray, shape (n,)
        Desired joint torques, Nm.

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


def positive_null_vector(P):
    """A tendon-force direction ``h > 0`` with ``P^T h = 0`` (pulls every tendon, moves no joint).

    Found by a linear programme (smallest ``sum(h)`` with ``h >= 1``), scaled so ``min(h) = 1``;
    results are cached per coupling matrix.

    Parameters
    ----------
    P : array_like, shape (m, n)

    Returns
    -------
    numpy.ndarray, shape (m,)

    Raises
    ------
    ValueError
        If no such direction exists (the tendons cannot all stay pulling at zero joint torque).

    Examples
    --------
    >>> positive_null_vector([[0.005], [-0.005]]).round(9)
    array([1., 1.])
    """
    P = np.atleast_2d(np.asarray(P, float))
    return np.array(_positive_null_vector(P.shape, P.tobytes()))


@functools.lru_cache(maxsize=64)
def _positive_null_vector(shape, data):
    P = np.frombuffer(data, dtype=float).reshape(shape)
    return tuple(_solve_positive_null_vector(P))


def _solve_positive_null_vector(P):
    P = np.atleast_2d(np.asarray(P, float))
    m, n = P.shape
    res = scipy.optimize.linprog(np.ones(m), A_eq=P.T, b_eq=np.zeros(n), bounds=[(1, None)] * m, method="highs")
    if not res.success:
        raise ValueError(f"expected a coupling matrix with a positive null-space direction of P^T; "
                         f"none exists for P of shape {P.shape} ({res.message})")
    return res.x / res.x.min()


def tendon_forces(tau, P, pretension, f_min=0.0):
    """Tendon forces for joint torques ``tau``: ``f = pinv(P^T) tau + alpha h``.

    ``h`` is :func:`positive_null_vector`; ``alpha = pretension`` unless a tendon would then carry
    less than ``f_min``, in which case ``alpha`` is raised just enough. ``P^T f = tau`` always.

    Parameters
    ----------
    tau : array_like, shape (n,)
        Joint torques, Nm.
    P : array_like, shape (m, n)
        Coupling matrix, m/rad.
    pretension : float
        Null-space force scale, N.
    f_min : float, optional
        Smallest allowed tendon force, N.

    Returns
    -------
    numpy.ndarray, shape (m,)
        Tendon forces, N.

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
        Wanted natural frequency of each force loop, rad/s.
    zeta : float, optional
        Wanted damping ratio.
    pretension : float, optional
        Pretension (N) at which the tendon stiffness ``phi'`` is evaluated.

    Returns
    -------
    (numpy.ndarray, numpy.ndarray)
        ``Kp`` (N/rad) and ``Kd`` (N s/rad), one per tendon.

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
        Wanted joint stiffness ``Kp_imp``, Nm/rad.
    zeta : float, optional
        Wanted damping ratio of the link.

    Returns
    -------
    (float, float)
        ``Kp_imp`` (Nm/rad) and ``Kd_imp`` (Nm s/rad).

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
        Joint impedance (Nm/rad, Nm s/rad).
    pretension : float
        Null-space force, N (sets the mechanical stiffness).
    feedforward : bool
        Add the desired force to the motor command.
    friction_compensation : bool
        Add the friction estimate (the finger's own friction: a perfect estimate).
    relative_damping : bool
        Damp ``theta' - E^-1 P q'`` (the motor motion that keeps the stretch constant) instead of
        ``theta'`` alone; with a moving link the pure motor damping of eq. 11.3 also brakes the link.
    torque_limit : float, optional
        Motor torque saturation, Nm.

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
            Wanted tendon forces, N.

        Returns
        -------
        numpy.ndarray, shape (m,)
            Motor torques, Nm (clipped to ``torque_limit`` when one is set).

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
            Joint target, rad.

        Returns
        -------
        numpy.ndarray, shape (m,)
            Tendon forces, N: the impedance torque spread by :func:`tendon_forces` on top of the pretension.

        Examples
        --------
        A target 0.1 rad away asks ``Kp_imp 0.1 = 1e-4`` Nm, i.e. +-0.01 N on the two 5 mm pulleys:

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
            Joint target, rad.

        Returns
        -------
        numpy.ndarray, shape (m,)
            Motor torques, Nm.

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
            Joint positions, rad.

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
        The fast poles, rad/s.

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
        The slow poles, rad/s.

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
        Control sample time, s (:func:`sampled_spectral_radius`).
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
        Motor positions (rad), velocities (rad/s) and desired positions (rad).
    Kp : float or array_like, shape (m,)
        Force loop position gain, N/rad.
    q : float or array_like, shape (n,), optional
        Joint positions (held), rad.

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
        Link inertia, kg m^2 (scalar, diagonal or n x n).
    Kp_imp : array_like
        Impedance stiffness, Nm/rad (scalar, diagonal or n x n).
    q, q_dot : array_like, shape (n,)
        Joint positions (rad) and velocities (rad/s).
    q_des : float or array_like, shape (n,), optional
        Joint target, rad.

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
        Link inertia (n x n; scalar or diagonal allowed), kg m^2.
    Kp_imp, Kd_imp : array_like
        Impedance stiffness (Nm/rad) and damping (Nm s/rad).
    P : array_like, shape (m, n)
        Coupling matrix, m/rad.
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


def _rhs(finger, tau, link_locked):
    m, n = finger.m, finger.n

    def f(t, x):
        theta, q, theta_dot, q_dot = x[:m], x[m:m + n], x[m + n:2 * m + n], x[2 * m + n:]
        thdd, qdd = finger.accelerations(theta, q, theta_dot, q_dot, tau)
        if link_locked:
            qdd = np.zeros(n)
            q_dot = np.zeros(n)
        return np.concatenate([theta_dot, q_dot, thdd, qdd])
    return f


def simulate(ctrl, t_final, reference, mode="position", x0=None, sample_time=CONTROL_DELAY,
             delay_samples=1, link_locked=False, rtol=1e-6, atol=1e-9, law=None):
    """Simulate the finger under ``ctrl`` with a sample-and-hold controller and a control delay.

    Every ``sample_time`` the controller reads the state and computes the motor torques; they are
    applied ``delay_samples`` samples later and held until the next update. Between updates the
    nonlinear model is integrated with :func:`scipy.integrate.solve_ivp`. With
    ``sample_time=None`` the controller acts continuously, without delay.

    Parameters
    ----------
    ctrl : FingerController
    t_final : float
        Duration, s.
    reference : callable
        ``reference(t)``: desired joint positions (``mode="position"``) or tendon forces
        (``mode="force"``).
    mode : {"position", "force"}
    x0 : array_like, optional
        Initial state ``[theta, q, theta', q']``; default :meth:`FingerController.equilibrium`.
    sample_time : float or None
    delay_samples : int
    link_locked : bool
        Hold the joints still (force experiments on a clamped finger).
    rtol, atol : float
        Tolerances of ``solve_ivp``.
    law : callable, optional
        ``law(x, reference_value) -> motor torques`` to use instead of ``ctrl``'s own law (``ctrl``
        still supplies the finger and the rest state), e.g. a controller written in a lab.

    Returns
    -------
    types.SimpleNamespace
        ``t``, ``x`` (rows are states), ``theta``, ``q``, ``theta_dot``, ``q_dot``, ``tau`` (applied
        torques), ``force`` (tendon forces), ``reference``.

    Examples
    --------
    >>> fg = default_finger()
    >>> Kp, Kd = force_gains_for_bandwidth(fg, 300.0)
    >>> ctrl = FingerController(fg, Kp, Kd)
    >>> out = simulate(ctrl, 0.02, lambda t: np.array([25.0, 25.0]), mode="force", link_locked=True)
    >>> bool(abs(out.force[-1, 0] - 25.0) < 0.5)
    True
    """
    fg = ctrl.finger
    m, n = fg.m, fg.n
    if mode not in ("position", "force"):
        raise ValueError(f"expected mode 'position' or 'force', got {mode!r}")
    if law is None:
        law = ctrl.motor_torque_for_position if mode == "position" else ctrl.motor_torque_for_forces
    x = ctrl.equilibrium() if x0 is None else np.asarray(x0, float).copy()

    if sample_time is None:
        def rhs(t, z):
            return _rhs(fg, law(z, reference(t)), link_locked)(t, z)
        t_eval = np.linspace(0.0, t_final, max(int(t_final / 1e-4), 2) + 1)
        sol = scipy.integrate.solve_ivp(rhs, (0.0, t_final), x, t_eval=t_eval, rtol=rtol, atol=atol, method="LSODA")
        ts, xs = sol.t, sol.y.T
        taus = np.array([law(z, reference(t)) for t, z in zip(ts, xs)])
    else:
        steps = int(round(t_final / sample_time))
        ts = np.arange(steps + 1) * sample_time
        xs = np.empty((steps + 1, x.size))
        taus = np.zeros((steps + 1, m))
        pending = [law(x, reference(0.0))] * delay_samples  # as if the controller had run before t = 0
        xs[0] = x
        for k in range(steps):
            pending.append(law(x, reference(ts[k])))
            tau = pending.pop(0)
            taus[k] = tau
            sol = scipy.integrate.solve_ivp(_rhs(fg, tau, link_locked), (ts[k], ts[k + 1]), x, rtol=rtol, atol=atol,
                                            first_step=ts[k + 1] - ts[k])
            x = sol.y[:, -1]
            xs[k + 1] = x
        taus[-1] = taus[-2] if steps else taus[-1]
    refs = np.array([np.atleast_1d(reference(t)) for t in ts])
    theta, q = xs[:, :m], xs[:, m:m + n]
    force = np.array([fg.tendon_force(a, b) for a, b in zip(theta, q)])
    return types.SimpleNamespace(t=ts, x=xs, theta=theta, q=q, theta_dot=xs[:, m + n:2 * m + n],
                                 q_dot=xs[:, 2 * m + n:], tau=taus, force=force, reference=refs)


def frequency_response(ctrl, omega, delay=0.0):
    """Gain and phase from ``q_des`` to ``q`` of the linearised loop at frequencies ``omega`` (rad/s).

    The reference enters through the impedance law (``q_des`` shifts the stiffness term); a pure
    control delay multiplies the controller's contribution by ``exp(-j omega delay)``.

    Parameters
    ----------
    ctrl : FingerController
    omega : array_like
        Frequencies, rad/s.
    delay : float, optional
        Control delay, s.

    Returns
    -------
    numpy.ndarray (complex)
        ``Q(j omega) / Q_des(j omega)`` for a single joint (first joint otherwise).

    Examples
    --------
    >>> fg = default_finger()
    >>> Kp, Kd = force_gains_for_bandwidth(fg, 1000.0)
    >>> round(float(abs(frequency_response(FingerController(fg, Kp, Kd, 4e-3, 2.4e-5), [1e-6])[0])), 6)
    1.0
    """
    fg = ctrl.finger
    m, n = fg.m, fg.n
    N = 2 * (m + n)
    A_cl = closed_loop_matrix(ctrl)
    # split into plant (no control) and controller parts: A_cl = A_plant + B_u K_x
    ctrl0 = dataclasses.replace(ctrl, Kp=0 * np.asarray(ctrl.Kp, float), Kd=0 * np.asarray(ctrl.Kd, float),
                                Kp_imp=0 * np.asarray(ctrl.Kp_imp, float), Kd_imp=0 * np.asarray(ctrl.Kd_imp, float),
                                feedforward=False, friction_compensation=False)
    A_plant = closed_loop_matrix(ctrl0)
    A_ctrl = A_cl - A_plant
    # q_des enters like -q inside the impedance stiffness term only (not through theta_des's P q)
    ctrl_imp0 = dataclasses.replace(ctrl, Kp_imp=0 * np.asarray(ctrl.Kp_imp, float))
    b_ref = -(A_cl - closed_loop_matrix(ctrl_imp0))[:, m:m + n] @ np.eye(n)[:, 0]
    out = []
    for w in np.atleast_1d(np.asarray(omega, float)):
        lag = np.exp(-1j * w * delay)
        Aw = A_plant + lag * A_ctrl
        x = np.linalg.solve(1j * w * np.eye(N) - Aw, lag * b_ref)
        out.append(x[m])
    return np.array(out)


def sine_gain(ctrl, omega, amplitude=0.01, periods=8, **simulate_options):
    """Gain ``|q| / |q_des|`` of the nonlinear finger for a sinusoidal joint target, measured by simulation.

    The target ``amplitude sin(omega t)`` is simulated with :func:`simulate` for ``periods`` periods;
    a sine, a cosine and an offset are fitted (least squares) to the joint motion of the second half.

    Parameters
    ----------
    ctrl : FingerController
    omega : float
        rad/s.
    amplitude : float
        rad; small, so the loop stays near its linearisation.
    periods : int
    **simulate_options
        Passed to :func:`simulate` (``sample_time``, ``delay_samples``...).

    Returns
    -------
    float

    Examples
    --------
    >>> fg = default_finger()
    >>> Kp, Kd = force_gains_for_bandwidth(fg, 1000.0)
    >>> bool(sine_gain(FingerController(fg, Kp, Kd, 4e-3, 2.4e-5), 300.0, periods=6) < 0.5)   # far above resonance
    True
    """
    T = periods * 2 * np.pi / omega
    out = simulate(ctrl, T, lambda t: np.array([amplitude * np.sin(omega * t)] * ctrl.finger.n), **simulate_options)
    keep = out.t > T / 2
    basis = np.column_stack([np.sin(omega * out.t[keep]), np.cos(omega * out.t[keep]), np.ones(keep.sum())])
    c = np.linalg.lstsq(basis, out.q[keep, 0], rcond=None)[0]
    return float(np.hypot(c[0], c[1]) / amplitude)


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
    """Largest force-loop bandwidth (rad/s) of :func:`force_gains_for_bandwidth` the sampled, delayed loop tolerates.

    Bisection on :func:`sampled_spectral_radius` = 1 (impedance from :func:`impedance_gains`).

    Parameters
    ----------
    finger : TendonFinger
        The finger.
    k_imp : float, optional
        Impedance stiffness, Nm/rad (its damping from :func:`impedance_gains`).
    pretension : float, optional
        Pretension, N.
    zeta : float, optional
        Damping ratio of the force loops.
    sample_time : float, optional
        Control sample time, s.
    delay_samples : int, optional
        Delay in whole samples.
    bounds : tuple of float, optional
        ``(low, high)`` bracket of bandwidths searched, rad/s.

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
