"""Integral action and PID control of the direct-drive arm carrying a pendulum load.

The arm of chapter 2 (inertia ``J``, viscous damping ``B``) now carries a load whose weight pulls it
down: with the angle ``theta`` measured from hanging straight down and ``mgl`` the load's weight times
the distance of its centre of mass from the axis,

    J theta'' + B theta' + mgl sin(theta) = u + tau_d,

where ``u`` is the motor torque (limited to ``|u| <= u_max``) and ``tau_d`` a constant disturbance
torque. Held at ``theta = r`` the arm needs the holding torque ``mgl sin r - tau_d``; around that
point the arm is linear with stiffness ``k = mgl cos r``, plant ``P(s) = 1 / (J s^2 + B s + k)``.

This module holds the arm, the PID gains in parallel and standard form, the loop's characteristic
polynomial, poles and pole-placement design, the steady-state errors of P and PD control, and the
discrete PID with anti-windup (:func:`pid_step`) that the simulator and lab 9 run.
"""
from __future__ import annotations

import dataclasses
import math

import control
import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from course.models.timeresp import TimeResponse

__all__ = [
    "PendulumArm",
    "PIDGains",
    "characteristic_polynomial",
    "closed_loop_poles",
    "gains_for_poles",
    "p_steady_state_error",
    "linear_p_steady_state_error",
    "pid_step",
    "ANTI_WINDUP",
    "simulate_pid",
]

#: The anti-windup schemes :func:`pid_step` knows.
ANTI_WINDUP = ("back-calculation", "clamping", "none")


@dataclasses.dataclass(frozen=True)
class PendulumArm:
    """The direct-drive arm with a pendulum load: ``J theta'' + B theta' + mgl sin(theta) = u + tau_d``.

    Parameters
    ----------
    J : float
        Inertia about the axis, rotor and load [kg m^2], > 0.
    B : float
        Viscous damping [N m s/rad], >= 0.
    mgl : float
        Weight of the load times the distance of its centre of mass from the axis [N m], >= 0;
        ``theta = 0`` hangs straight down.

    Examples
    --------
    >>> arm = PendulumArm(J=0.05, B=0.1, mgl=0.5)
    >>> round(arm.holding_torque(math.pi / 2), 6), round(arm.stiffness(0.0), 6)
    (0.5, 0.5)
    """

    J: float
    B: float
    mgl: float

    def __post_init__(self):
        if not self.J > 0:
            raise ValueError(f"expected an inertia J > 0, got {self.J}")
        if not self.B >= 0:
            raise ValueError(f"expected a damping B >= 0, got {self.B}")
        if not self.mgl >= 0:
            raise ValueError(f"expected a load mgl >= 0, got {self.mgl}")

    def gravity_torque(self, theta):
        """Return the torque the load's weight needs to be balanced at ``theta``: ``mgl sin(theta)``.

        Parameters
        ----------
        theta : float or array_like
            Angle from hanging down [rad].

        Returns
        -------
        float or numpy.ndarray
            Torque in N m (positive: the weight pulls toward ``theta = 0`` from positive angles).

        Examples
        --------
        >>> round(float(PendulumArm(1.0, 0.0, 2.0).gravity_torque(math.pi / 6)), 12)
        1.0
        """
        return self.mgl * np.sin(theta)

    def holding_torque(self, r, tau_d=0.0):
        """Return the motor torque that holds the arm at rest at ``r`` against the load and ``tau_d``.

        Parameters
        ----------
        r : float
            Angle [rad].
        tau_d : float, optional
            Constant disturbance torque [N m], positive in the direction of increasing angle.

        Returns
        -------
        float
            ``mgl sin r - tau_d`` in N m.

        Examples
        --------
        >>> PendulumArm(1.0, 0.0, 2.0).holding_torque(0.0, tau_d=0.5)
        -0.5
        """
        return float(self.mgl * math.sin(r) - tau_d)

    def stiffness(self, r):
        """Return the linearised gravity stiffness ``k = mgl cos r`` at the operating angle ``r`` [N m/rad].

        Parameters
        ----------
        r : float
            Operating angle [rad]; above the horizontal (``|r| > pi/2``) ``k`` is negative.

        Returns
        -------
        float

        Examples
        --------
        >>> round(PendulumArm(1.0, 0.0, 2.0).stiffness(math.pi / 3), 12)
        1.0
        """
        return float(self.mgl * math.cos(r))

    def plant(self, r):
        """Return the linearised plant ``P(s) = 1 / (J s^2 + B s + k)`` from torque to angle at ``r``.

        Parameters
        ----------
        r : float
            Operating angle [rad].

        Returns
        -------
        control.TransferFunction

        Examples
        --------
        >>> PendulumArm(0.5, 0.1, 2.0).plant(0.0).den[0][0].tolist()
        [0.5, 0.1, 2.0]
        """
        return control.tf([1.0], [self.J, self.B, self.stiffness(r)])

    def rhs(self, theta, omega, u, tau_d=0.0):
        """Return the angular acceleration of the nonlinear arm [rad/s^2].

        Parameters
        ----------
        theta, omega : float
            Angle [rad] and rate [rad/s].
        u : float
            Motor torque after the limit [N m].
        tau_d : float, optional
            Disturbance torque [N m].

        Returns
        -------
        float

        Examples
        --------
        >>> PendulumArm(2.0, 0.0, 0.0).rhs(0.0, 0.0, 1.0)
        0.5
        """
        return (u + tau_d - self.B * omega - self.mgl * math.sin(theta)) / self.J


@dataclasses.dataclass(frozen=True)
class PIDGains:
    """PID gains in parallel form, ``C(s) = Kp + Ki/s + Kd s / (Tf s + 1)``.

    Parameters
    ----------
    Kp : float
        Proportional gain [N m/rad].
    Ki : float
        Integral gain (N m/(rad s)).
    Kd : float
        Derivative gain [N m s/rad].
    Tf : float, optional
        Time constant of the derivative's first-order filter [s]; 0 for an unfiltered derivative.

    Examples
    --------
    >>> g = PIDGains.from_standard(K=2.0, Ti=0.5, Td=0.1, N=10)
    >>> g
    PIDGains(Kp=2.0, Ki=4.0, Kd=0.2, Tf=0.01)
    >>> tuple(round(v, 12) for v in g.standard())
    (2.0, 0.5, 0.1, 10.0)
    """

    Kp: float
    Ki: float
    Kd: float
    Tf: float = 0.0

    def __post_init__(self):
        if not self.Tf >= 0:
            raise ValueError(f"expected a filter time constant Tf >= 0, got {self.Tf}")

    @classmethod
    def from_standard(cls, K, Ti, Td, N=None):
        """Build the gains from the standard (ISA) form ``K (1 + 1/(Ti s) + Td s / (Td s / N + 1))``.

        Parameters
        ----------
        K : float
            Controller gain [N m/rad].
        Ti : float
            Integral (reset) time [s], > 0.
        Td : float
            Derivative time [s], >= 0.
        N : float, optional
            Derivative filter ratio: the filter time constant is ``Td / N``; None for no filter.

        Returns
        -------
        PIDGains
            ``Kp = K``, ``Ki = K / Ti``, ``Kd = K Td``, ``Tf = Td / N``.

        Examples
        --------
        >>> PIDGains.from_standard(4.0, 2.0, 0.25)
        PIDGains(Kp=4.0, Ki=2.0, Kd=1.0, Tf=0.0)
        """
        if not Ti > 0:
            raise ValueError(f"expected an integral time Ti > 0, got {Ti}")
        Tf = 0.0 if N is None else Td / N
        return cls(Kp=float(K), Ki=float(K / Ti), Kd=float(K * Td), Tf=float(Tf))

    def standard(self):
        """Return the standard form ``(K, Ti, Td, N)``; ``N`` is ``inf`` without a filter.

        Returns
        -------
        tuple of float
            ``K = Kp``, ``Ti = Kp / Ki``, ``Td = Kd / Kp``, ``N = Td / Tf``.

        Examples
        --------
        >>> PIDGains(4.0, 2.0, 1.0).standard()
        (4.0, 2.0, 0.25, inf)
        """
        if self.Kp == 0 or self.Ki == 0:
            raise ValueError("the standard form needs Kp != 0 and Ki != 0")
        Td = self.Kd / self.Kp
        N = math.inf if self.Tf == 0 else Td / self.Tf
        return (self.Kp, self.Kp / self.Ki, Td, N)

    def tf(self):
        """Return the controller ``C(s)`` as a transfer function.

        Returns
        -------
        control.TransferFunction
            ``(Kp s (Tf s + 1) + Ki (Tf s + 1) + Kd s^2) / (s (Tf s + 1))``.

        Examples
        --------
        >>> PIDGains(2.0, 1.0, 0.5).tf().num[0][0].tolist()
        [0.5, 2.0, 1.0]
        """
        filt = np.array([self.Tf, 1.0])
        num = np.polyadd(np.polyadd(self.Kp * np.polymul([1.0, 0.0], filt), self.Ki * filt), [self.Kd, 0.0, 0.0])
        den = np.polymul([1.0, 0.0], filt)
        num, den = np.trim_zeros(num, "f"), np.trim_zeros(den, "f")
        return control.tf(num, den)

    def as_dict(self):
        """Return ``{"Kp", "Ki", "Kd", "Tf"}`` (what lab 9 passes around).

        Returns
        -------
        dict of str to float

        Examples
        --------
        >>> PIDGains(1.0, 2.0, 3.0).as_dict()
        {'Kp': 1.0, 'Ki': 2.0, 'Kd': 3.0, 'Tf': 0.0}
        """
        return dataclasses.asdict(self)


def characteristic_polynomial(arm, r, gains):
    """Return the characteristic polynomial of the PID loop around the arm linearised at ``r``.

    With ``P = 1/(J s^2 + B s + k)``, ``k = mgl cos r``, and ``C = Kp + Ki/s + Kd s/(Tf s + 1)``, the
    closed loop's denominator is ``(J s^2 + B s + k) s (Tf s + 1) + Kp s (Tf s + 1) + Ki (Tf s + 1) + Kd s^2``:

        J Tf s^4 + (J + B Tf) s^3 + (B + k Tf + Kp Tf + Kd) s^2 + (k + Kp + Ki Tf) s + Ki.

    Derivative on the error or on the measurement gives the same polynomial (only the zeros differ).

    Parameters
    ----------
    arm : PendulumArm
    r : float
        Operating angle [rad].
    gains : PIDGains

    Returns
    -------
    numpy.ndarray
        Coefficients, highest power first: 5 of them with a filter, 4 when ``Tf = 0``.

    Examples
    --------
    >>> characteristic_polynomial(PendulumArm(1.0, 2.0, 3.0), 0.0, PIDGains(4.0, 5.0, 6.0)).tolist()
    [1.0, 8.0, 7.0, 5.0]
    """
    J, B, k = arm.J, arm.B, arm.stiffness(r)
    Kp, Ki, Kd, Tf = gains.Kp, gains.Ki, gains.Kd, gains.Tf
    poly = np.array([J * Tf, J + B * Tf, B + k * Tf + Kp * Tf + Kd, k + Kp + Ki * Tf, Ki], dtype=float)
    return poly[1:] if Tf == 0 else poly


def closed_loop_poles(arm, r, gains):
    """Return the poles of the linearised PID loop, rightmost first.

    Parameters
    ----------
    arm : PendulumArm
    r : float
        Operating angle [rad].
    gains : PIDGains

    Returns
    -------
    numpy.ndarray, complex
        The roots of :func:`characteristic_polynomial` [rad/s], ordered by decreasing real part.

    Examples
    --------
    >>> arm = PendulumArm(0.1, 0.2, 0.5)
    >>> g = gains_for_poles(arm, 0.3, [-5.0, -6.0, -7.0])
    >>> closed_loop_poles(arm, 0.3, g).real.round(9).tolist()
    [-5.0, -6.0, -7.0]
    """
    poles = np.roots(characteristic_polynomial(arm, r, gains)).astype(complex)
    return poles[np.lexsort((-poles.imag, -poles.real))]


def gains_for_poles(arm, r, poles):
    """Place the poles of the linearised PID loop: three poles without a filter, four with one.

    Matching ``J (s - p1)(s - p2)(s - p3)`` with ``J s^3 + (B + Kd) s^2 + (k + Kp) s + Ki`` gives
    ``Kd = J c2 - B``, ``Kp = J c1 - k``, ``Ki = J c0``. With four poles the leading coefficients
    fix the filter too: ``c3 = 1/Tf + B/J``, then ``Ki``, ``Kp`` and ``Kd`` follow in turn.

    Parameters
    ----------
    arm : PendulumArm
    r : float
        Operating angle [rad].
    poles : sequence of complex
        Three or four poles (complex ones in conjugate pairs) [rad/s].

    Returns
    -------
    PIDGains

    Raises
    ------
    ValueError
        For a number of poles other than 3 or 4, or four poles too slow for a positive ``Tf``.

    Examples
    --------
    >>> gains_for_poles(PendulumArm(1.0, 1.0, 2.0), 0.0, [-1.0, -1.0, -1.0])
    PIDGains(Kp=1.0, Ki=1.0, Kd=2.0, Tf=0.0)
    """
    c = np.real_if_close(np.poly(np.asarray(poles, dtype=complex)), tol=1e6).real
    J, B, k = arm.J, arm.B, arm.stiffness(r)
    if len(poles) == 3:
        return PIDGains(Kp=float(J * c[2] - k), Ki=float(J * c[3]), Kd=float(J * c[1] - B), Tf=0.0)
    if len(poles) == 4:
        if not c[1] > B / J:
            raise ValueError(f"the poles' sum {-c[1]:.4g} must be below -B/J = {-B / J:.4g} for a positive Tf")
        Tf = 1.0 / (c[1] - B / J)
        Ki = c[4] * J * Tf
        Kp = c[3] * J * Tf - k - Ki * Tf
        Kd = c[2] * J * Tf - B - k * Tf - Kp * Tf
        return PIDGains(Kp=float(Kp), Ki=float(Ki), Kd=float(Kd), Tf=float(Tf))
    raise ValueError(f"expected 3 poles (no filter) or 4 (with the derivative filter), got {len(poles)}")


def p_steady_state_error(arm, r, Kp, tau_d=0.0):
    """Return the steady-state error ``r - theta`` of P (or PD) control, from the nonlinear balance.

    At rest the derivative term is zero, so P and PD settle where ``Kp (r - theta) = mgl sin(theta) - tau_d``;
    the root is bracketed around ``r`` and found by bisection (Brent).

    Parameters
    ----------
    arm : PendulumArm
    r : float
        Reference angle [rad], with ``|r| < pi``.
    Kp : float
        Proportional gain [N m/rad], above ``mgl`` so the rest point is unique near ``r``.
    tau_d : float, optional
        Disturbance torque [N m].

    Returns
    -------
    float
        The error in rad.

    Examples
    --------
    >>> round(p_steady_state_error(PendulumArm(1.0, 1.0, 1.0), math.pi / 2, 10.0), 6)
    0.099505
    """
    if not Kp > arm.mgl:
        raise ValueError(f"expected Kp > mgl = {arm.mgl} (a unique rest point), got {Kp}")

    def balance(e):
        return Kp * e - arm.mgl * math.sin(r - e) + tau_d

    bound = (arm.mgl + abs(tau_d)) / Kp
    return float(brentq(balance, -bound - 1e-12, bound + 1e-12, xtol=1e-14))


def linear_p_steady_state_error(arm, r, Kp, tau_d=0.0):
    """Return the steady-state error of P control on the arm linearised at ``r`` (final-value theorem).

    The load is the constant torque ``mgl sin r - tau_d`` the motor must supply; through the loop's
    disturbance path ``P/(1 + Kp P)``, at ``s = 0``, it costs the error ``(mgl sin r - tau_d)/(Kp + k)``.

    Parameters
    ----------
    arm : PendulumArm
    r : float
        Reference angle [rad].
    Kp : float
        Proportional gain [N m/rad].
    tau_d : float, optional
        Disturbance torque [N m].

    Returns
    -------
    float
        The error in rad.

    Examples
    --------
    >>> round(linear_p_steady_state_error(PendulumArm(1.0, 1.0, 1.0), math.pi / 2, 10.0), 6)
    0.1
    """
    return arm.holding_torque(r, tau_d) / (Kp + arm.stiffness(r))


def pid_step(params, state, r, y):
    """Advance the discrete PID with derivative filter, torque limit and anti-windup by one period.

    With ``e = r - y``, period ``Ts``, limit ``u_max`` and tracking time ``Tt``:

    * ``P = Kp e``
    * ``D = (Tf D_prev - Kd (y - y_prev)) / (Tf + Ts)``: the filtered derivative of the *measurement*
      (backward Euler; no kick when ``r`` steps), ``y_prev = y`` on the first call
    * ``v = P + I + D``, ``u = min(max(v, -u_max), u_max)``
    * back-calculation: ``I <- I + Ts (Ki e + (u - v) / Tt)``; clamping: ``I <- I + Ts Ki e`` unless
      the output is saturated and ``e`` pushes further into the limit; none: ``I <- I + Ts Ki e``.

    Parameters
    ----------
    params : dict
        ``Kp, Ki, Kd, Tf, Ts, u_max, Tt`` (floats; ``u_max`` may be ``inf``) and optionally
        ``"anti_windup"``, one of :data:`ANTI_WINDUP` (back-calculation by default).
    state : tuple or None
        ``(I, D, y_prev)`` returned by the previous call; None on the first call.
    r, y : float
        Reference and measured angle [rad].

    Returns
    -------
    u : float
        Motor torque for this period [N m], within the limit.
    state : tuple of float
        ``(I, D, y)`` for the next call.

    Examples
    --------
    >>> p = {"Kp": 10.0, "Ki": 5.0, "Kd": 1.0, "Tf": 0.01, "Ts": 0.01, "u_max": 2.0, "Tt": 0.1}
    >>> u, s = pid_step(p, None, 1.0, 0.0)
    >>> u, s
    (2.0, (-0.75, 0.0, 0.0))
    """
    Kp, Ki, Kd, Tf, Ts = params["Kp"], params["Ki"], params["Kd"], params["Tf"], params["Ts"]
    u_max = params["u_max"]
    scheme = params.get("anti_windup", "back-calculation")
    if scheme not in ANTI_WINDUP:
        raise ValueError(f"anti_windup must be one of {ANTI_WINDUP}, got {scheme!r}")
    I, D, y_prev = (0.0, 0.0, y) if state is None else state
    e = r - y
    D = (Tf * D - Kd * (y - y_prev)) / (Tf + Ts)
    v = Kp * e + I + D
    u = min(max(v, -u_max), u_max)
    if scheme == "back-calculation":
        I = I + Ts * (Ki * e + (u - v) / params["Tt"])
    elif scheme == "clamping":
        if u == v or e * v < 0:
            I = I + Ts * Ki * e
    else:
        I = I + Ts * Ki * e
    return float(u), (float(I), float(D), float(y))


def simulate_pid(arm, params, r, seconds, theta0=0.0, tau_d=0.0, t_disturbance=0.0, step=pid_step):
    """Simulate the nonlinear arm under a discrete PID (zero-order hold), with ``solve_ivp`` between samples.

    This is the independent reference for the pymunk scene: the arm's equation integrated to
    ``rtol = 1e-9`` over each control period with the torque held.

    Parameters
    ----------
    arm : PendulumArm
    params : dict
        As for :func:`pid_step` (``Ts`` is the control period).
    r : float
        Reference angle [rad], held from ``t = 0``.
    seconds : float
        Duration [s].
    theta0 : float, optional
        Initial angle [rad], at rest.
    tau_d : float, optional
        Disturbance torque [N m], acting from ``t_disturbance`` on.
    t_disturbance : float, optional
        When the disturbance starts [s].
    step : callable, optional
        The controller step, ``step(params, state, r, y) -> (u, state)``.

    Returns
    -------
    TimeResponse
        Unpacks as ``t, y``: the sample times [s] and the angle at each sample [rad] (also named
        ``theta``); ``u`` is the torque held from each sample [N m].

    Examples
    --------
    >>> arm = PendulumArm(0.05, 0.1, 0.5)
    >>> p = dict(gains_for_poles(arm, 0.5, [-8, -8, -8]).as_dict(), Ts=0.01, u_max=math.inf, Tt=1.0)
    >>> t, th = resp = simulate_pid(arm, p, 0.5, 3.0)
    >>> round(float(th[-1]), 4), round(float(resp.u[-1]), 4)
    (0.5, 0.2397)
    """
    Ts = params["Ts"]
    n = int(round(seconds / Ts))
    t = np.arange(n) * Ts
    theta, u_log = np.empty(n), np.empty(n)
    x = np.array([theta0, 0.0])
    state = None
    for i in range(n):
        theta[i] = x[0]
        u, state = step(params, state, r, float(x[0]))
        u_log[i] = u
        d = tau_d if t[i] >= t_disturbance - 1e-12 else 0.0
        sol = solve_ivp(lambda _, z: [z[1], arm.rhs(z[0], z[1], u, d)], (0.0, Ts), x, rtol=1e-9, atol=1e-12)
        x = sol.y[:, -1]
    return TimeResponse(t, theta, u=u_log, signals={"theta": theta})
