"""The tendon-driven finger: the exponential tendon law, :class:`TendonFinger`, the default finger, its parameters.

Also the tendon geometry every controller needs: a positive null-space direction of ``P^T``
(:func:`positive_null_vector`) and the pretension that sets a joint stiffness.
"""
from __future__ import annotations

import dataclasses
import functools

import numpy as np
import scipy.optimize

from course.models.sources import STIFFNESS_RANGE, TABLE_12_1

__all__ = [
    "PARAMETERS",
    "CONTROL_DELAY",
    "ExponentialTendon",
    "TendonFinger",
    "default_finger",
    "pretension_for_joint_stiffness",
    "positive_null_vector",
    "link_damping_ratio",
]


#: Control delay of the thesis's finger (sec. 11.2), seconds.
CONTROL_DELAY = 333e-6


_R = 5e-3                       # pulley radius (motor and joint), m -- assumed

_NOMINAL_PRETENSION = 20.0      # N -- assumed; at it the joint stiffness is Table 12.1's k

_S_C = 2e-3                     # stiffening length of the tendon law, m -- assumed

_LINK_VISCOUS = 2e-5            # N m s/rad -- assumed, see _LINK_VISCOUS_NOTE


def link_damping_ratio(d_q, stiffness, inertia=TABLE_12_1["m"]):
    """Damping ratio ``d_q / (2 sqrt(k M))`` of a link of inertia ``M`` on a spring ``k`` with viscous friction ``d_q``.

    Parameters
    ----------
    d_q : float
        Joint viscous friction [N m s/rad].
    stiffness : float
        Spring (mechanical or impedance) stiffness [N m/rad].
    inertia : float, optional
        Link inertia [kg m^2] (Table 12.1's ``m`` by default).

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
    f"{link_damping_ratio(TABLE_12_1['d_q'], TABLE_12_1['k']):.2f} on the {TABLE_12_1['k']:g} N m/rad spring and "
    f"{link_damping_ratio(TABLE_12_1['d_q'], 4e-3):.0f} on a 4e-3 N m/rad impedance, so no impedance could be felt; "
    f"{_LINK_VISCOUS:g} gives {link_damping_ratio(_LINK_VISCOUS, TABLE_12_1['k']):.3f} on the spring. "
    "Chapters 9-10's flexible joint keeps Table 12.1's value: a different joint")


#: Every parameter of :func:`default_finger`, with its value, unit and where it comes from.
PARAMETERS = {
    "motor_inertia": (TABLE_12_1["b"], "kg m^2", "Table 12.1 (b)"),
    "link_inertia": (TABLE_12_1["m"], "kg m^2", "Table 12.1 (m)"),
    "joint_stiffness_nominal": (TABLE_12_1["k"], "N m/rad", "Table 12.1 (k), reached at the nominal pretension"),
    "motor_viscous": (TABLE_12_1["d_theta"], "N m s/rad", "Table 12.1 (d_theta)"),
    "stiffness_range": (STIFFNESS_RANGE, "N m/rad", "Fig. 12.3/12.4 range of adjustable stiffness"),
    "pulley_radius": (_R, "m", "assumed (motor and joint pulleys alike)"),
    "nominal_pretension": (_NOMINAL_PRETENSION, "N", "assumed"),
    "stiffening_length": (_S_C, "m", "assumed (tendon law phi' = k0 + phi/s_c)"),
    "motor_coulomb": (0.02, "N m", "assumed"),
    "coulomb_velocity": (0.05, "rad/s", "assumed (tanh smoothing of the Coulomb friction)"),
    "link_viscous": (_LINK_VISCOUS, "N m s/rad", _LINK_VISCOUS_NOTE),
    "control_delay": (CONTROL_DELAY, "s", "sec. 11.2"),
    "sample_time": (CONTROL_DELAY, "s", "assumed: one sample of delay at a 3 kHz rate"),
}


@dataclasses.dataclass(frozen=True)
class ExponentialTendon:
    """Tendon force law ``phi(s) = k0 s_c (exp(s/s_c) - 1)``, strictly increasing in the stretch.

    Parameters
    ----------
    k0 : float
        Stiffness at zero stretch [N/m] (> 0).
    s_c : float
        Stiffening length [m] (> 0): the stiffness is ``k0 + f / s_c``.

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
        """Tendon force [N] at stretch ``s`` [m].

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
        """``d phi / d s`` [N/m] at stretch ``s``.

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
        """Stiffness [N/m] of a tendon carrying force ``f``.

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
        """Inverse law: the stretch [m] that gives force ``f`` (needs ``f > -k0 s_c``).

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
        Diagonal of ``B`` [kg m^2].
    link_inertia : array_like, shape (n, n)
        ``M`` (constant: a single joint, or small motions) [kg m^2].
    pulley : array_like, shape (m,)
        Motor pulley radii (diagonal of ``E``) [m].
    coupling : array_like, shape (m, n)
        ``P``: tendon travel per joint radian [m/rad].
    tendon : ExponentialTendon
        The force law, the same for every tendon.
    motor_viscous, motor_coulomb : array_like, shape (m,)
        Motor friction ``b_m = -(d theta' + c tanh(theta' / v))``: ``d`` [N m s/rad] and ``c`` [N m].
    coulomb_velocity : float
        ``v`` of the tanh smoothing [rad/s].
    link_viscous : array_like, shape (n,)
        Joint viscous friction ``D_q`` [N m s/rad].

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
        """Tendon stretches ``E theta - P q`` [m].

        Parameters
        ----------
        theta : array_like, shape (m,)
            Motor positions [rad].
        q : array_like, shape (n,)
            Joint positions [rad].

        Returns
        -------
        numpy.ndarray, shape (m,)
            Stretch of each tendon [m].

        Examples
        --------
        Turning the joint by 0.01 rad with both motors at 0.01 rad relaxes one tendon and
        stretches the other by ``2 r 0.01 = 1e-4`` m:

        >>> bool(np.allclose(default_finger().stretch([0.01, 0.01], [0.01]), [0.0, 1e-4]))
        True
        """
        return self.pulley * np.asarray(theta, float) - self.coupling @ np.atleast_1d(np.asarray(q, float))

    def tendon_force(self, theta, q):
        """Tendon forces ``phi(E theta - P q)`` [N].

        Parameters
        ----------
        theta : array_like, shape (m,)
            Motor positions [rad].
        q : array_like, shape (n,)
            Joint positions [rad].

        Returns
        -------
        numpy.ndarray, shape (m,)
            Force in each tendon [N].

        Examples
        --------
        >>> fg = default_finger()
        >>> theta = fg.motor_positions_for_forces([20.0, 30.0], [0.1])
        >>> fg.tendon_force(theta, [0.1]).round(9)
        array([20., 30.])
        """
        return self.tendon.force(self.stretch(theta, q))

    def motor_friction(self, theta_dot):
        """Friction torque acting on the motors (opposes the motion) [N m].

        Parameters
        ----------
        theta_dot : array_like, shape (m,)
            Motor velocities [rad/s].

        Returns
        -------
        numpy.ndarray, shape (m,)
            ``-(d theta' + c tanh(theta' / v))`` for each motor [N m].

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
            Wanted tendon forces [N] (each above ``-k0 s_c``).
        q : array_like, shape (n,)
            Joint positions [rad].

        Returns
        -------
        numpy.ndarray, shape (m,)
            Motor positions ``E^-1 (phi^-1(f) + P q)`` [rad].

        Examples
        --------
        With no force the tendons are just taut, so the motors follow the joint through the pulleys:

        >>> default_finger().motor_positions_for_forces([0.0, 0.0], [0.2]).round(12)
        array([ 0.2, -0.2])
        """
        return (self.tendon.stretch(f) + self.coupling @ np.atleast_1d(np.asarray(q, float))) / self.pulley

    def joint_stiffness(self, f):
        """Mechanical joint stiffness ``P^T diag(phi') P`` [N m/rad] with tendon forces ``f``, motors held.

        Parameters
        ----------
        f : float or array_like, shape (m,)
            Tendon forces [N] (a scalar means the same force in every tendon).

        Returns
        -------
        numpy.ndarray, shape (n, n)
            Joint stiffness [N m/rad].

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
            Motor (shape (m,)) and joint (shape (n,)) positions [rad].
        theta_dot, q_dot : array_like
            Motor and joint velocities [rad/s].
        tau_m : array_like, shape (m,)
            Motor torques [N m].
        tau_ext : float or array_like, shape (n,), optional
            External torque on the joints [N m].

        Returns
        -------
        theta_ddot : numpy.ndarray, shape (m,)
            Motor accelerations [rad/s^2].
        q_ddot : numpy.ndarray, shape (n,)
            Joint accelerations [rad/s^2].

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
    stiffness ``2 r^2 phi'`` equals Table 12.1's ``k = 0.605`` N m/rad.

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
        Wanted joint stiffness [N m/rad].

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


def positive_null_vector(P):
    """A tendon-force direction ``h > 0`` with ``P^T h = 0`` (pulls every tendon, moves no joint).

    The solution of a linear programme (smallest ``sum(h)`` with ``h >= 1``), scaled so ``min(h) = 1``;
    when the null space of ``P^T`` is one-dimensional that is its direction scaled to ``min(h) = 1``
    (read from the SVD), otherwise the programme is solved. Results are cached per coupling matrix.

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
    # A one-dimensional null space (m tendons on m - 1 independent joints, the usual finger) is a single
    # direction v: the programme's feasible set is the ray t v with t >= 1 / min(v) when v > 0, so its answer,
    # scaled to min 1, is v / min(v), read off the SVD without the solver. Any other case goes to the solver.
    _, sv, vh = np.linalg.svd(P.T)
    rank = int(np.sum(sv > max(m, n) * np.finfo(float).eps * (sv[0] if sv.size else 0.0)))
    if m - rank == 1:
        v = vh[-1] * np.sign(vh[-1].sum())
        if v.min() > 1e-9 * v.max():
            return v / v.min()
    res = scipy.optimize.linprog(np.ones(m), A_eq=P.T, b_eq=np.zeros(n), bounds=[(1, None)] * m, method="highs")
    if not res.success:
        raise ValueError(f"expected a coupling matrix with a positive null-space direction of P^T; "
                         f"none exists for P of shape {P.shape} ({res.message})")
    return res.x / res.x.min()
