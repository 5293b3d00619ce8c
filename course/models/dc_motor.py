# course/models/dc_motor.py
"""The permanent-magnet DC motor as a lumped electrical and mechanical system.

Equations (SI units throughout; angles in radians)::

    armature loop   V = R I + L dI/dt + Kb w        (w = dtheta/dt, eq. 6.23 of the notes)
    rotor           J dw/dt + B w = Kt I - tau_load

``Kt`` (N m / A) and ``Kb`` (V s / rad) are the same number in SI units: the power balance of
:func:`power_balance` shows why. Data sheets often quote the back-emf constant in V/krpm;
convert it with :func:`volts_per_krpm_to_si` before building a :class:`DCMotor`.
"""
from __future__ import annotations

import dataclasses
import math

import control
import numpy as np

__all__ = ["DCMotor", "power_balance", "volts_per_krpm_to_si", "rpm_to_rad_per_s",
           "rad_per_s_to_rpm"]


def _scaled(x, factor):
    """``factor * x`` as a float for a scalar and as an ndarray for an array."""
    return factor * np.asarray(x, dtype=float) if np.ndim(x) else factor * float(x)


def rpm_to_rad_per_s(rpm):
    """Convert revolutions per minute to radians per second.

    Parameters
    ----------
    rpm : float or array_like
        Speed in rev/min.

    Returns
    -------
    float or ndarray
        Speed in rad/s.

    Examples
    --------
    >>> round(rpm_to_rad_per_s(60.0), 6)
    6.283185
    """
    return _scaled(rpm, 2.0 * math.pi / 60.0)


def rad_per_s_to_rpm(omega):
    """Convert radians per second to revolutions per minute.

    Parameters
    ----------
    omega : float or array_like
        Speed in rad/s.

    Returns
    -------
    float or ndarray
        Speed in rev/min.

    Examples
    --------
    >>> round(rad_per_s_to_rpm(2 * math.pi), 6)
    60.0
    """
    return _scaled(omega, 60.0 / (2.0 * math.pi))


def volts_per_krpm_to_si(k_volts_per_krpm):
    """Convert a back-emf constant quoted in V per 1000 rpm into V s/rad (= N m/A).

    Parameters
    ----------
    k_volts_per_krpm : float
        Back-emf constant in volts per thousand revolutions per minute.

    Returns
    -------
    float
        The same constant in V s/rad, numerically equal to the torque constant in N m/A.

    Examples
    --------
    >>> round(volts_per_krpm_to_si(2.46), 5)   # a small motor: about 23.5 mN m/A
    0.02349
    """
    return float(k_volts_per_krpm) / rpm_to_rad_per_s(1000.0)


def _positive(name, value, *, allow_zero=False):
    value = float(value)
    ok = value >= 0.0 if allow_zero else value > 0.0
    if not (ok and math.isfinite(value)):
        bound = ">= 0" if allow_zero else "> 0"
        raise ValueError(f"DCMotor: expected a finite {name} {bound}, got {value!r}")
    return value


@dataclasses.dataclass(frozen=True)
class DCMotor:
    """A permanent-magnet DC motor with armature resistance, inductance and a viscous rotor.

    Parameters
    ----------
    R : float
        Armature resistance, ohm (> 0).
    L : float
        Armature inductance [H] (>= 0; 0 means the electrical dynamics are ignored).
    Kt : float
        Torque constant [N m/A] (> 0).
    J : float
        Inertia on the motor shaft [kg m^2] (> 0): rotor plus anything reflected onto it
        (see :func:`course.models.gearbox.reflected_inertia`).
    B : float
        Viscous friction on the motor shaft [N m s/rad] (>= 0).
    Kb : float, optional
        Back-emf constant, V s/rad. Defaults to ``Kt``, which is what energy conservation
        requires in SI units; pass it only to study a motor whose constants disagree.

    Examples
    --------
    >>> m = DCMotor(R=2.0, L=1e-3, Kt=0.05, J=1e-5, B=1e-6)
    >>> m.Kb == m.Kt
    True
    >>> round(m.stall_torque(12.0), 6)
    0.3
    """

    R: float
    L: float
    Kt: float
    J: float
    B: float
    Kb: float | None = None

    def __post_init__(self):
        for name, zero_ok in (("R", False), ("L", True), ("Kt", False), ("J", False), ("B", True)):
            object.__setattr__(self, name, _positive(name, getattr(self, name), allow_zero=zero_ok))
        kb = self.Kt if self.Kb is None else _positive("Kb", self.Kb)
        object.__setattr__(self, "Kb", kb)

    # -- transfer functions ------------------------------------------------------------------
    def _speed_den(self, inductance):
        if inductance and self.L > 0.0:
            # (L s + R)(J s + B) + Kt Kb
            return [self.L * self.J, self.L * self.B + self.R * self.J, self.R * self.B + self.Kt * self.Kb]
        return [self.R * self.J, self.R * self.B + self.Kt * self.Kb]

    def speed_tf(self, inductance=True):
        """Return the transfer function from armature voltage to shaft speed, W(s)/V(s).

        Parameters
        ----------
        inductance : bool, optional
            Keep the armature inductance (second order). With ``False`` (or ``L == 0``) the
            current follows the voltage instantly and the model is first order.

        Returns
        -------
        control.TransferFunction
            ``Kt / ((L s + R)(J s + B) + Kt Kb)`` [(rad/s)/V].

        Examples
        --------
        >>> m = DCMotor(R=2.0, L=1e-3, Kt=0.05, J=1e-5, B=0.0)
        >>> G = m.speed_tf(inductance=False)
        >>> round(float(G.dcgain()), 6)   # no-load speed per volt = 1/Kb when B = 0
        20.0
        """
        return control.tf([self.Kt], self._speed_den(inductance))

    def position_tf(self, inductance=True):
        """Return the transfer function from armature voltage to shaft angle, Theta(s)/V(s).

        Parameters
        ----------
        inductance : bool, optional
            As in :meth:`speed_tf`.

        Returns
        -------
        control.TransferFunction
            :meth:`speed_tf` divided by ``s`` (the angle integrates the speed), rad/V.

        Examples
        --------
        >>> m = DCMotor(R=2.0, L=1e-3, Kt=0.05, J=1e-5, B=1e-6)
        >>> [round(float(abs(p)), 9) for p in m.position_tf(inductance=False).poles()][-1]
        0.0
        """
        return control.tf([self.Kt], list(self._speed_den(inductance)) + [0.0])

    # -- steady state --------------------------------------------------------------------------
    def stall_current(self, V):
        """Return the current drawn with the rotor held still, ``V / R`` [A].

        Parameters
        ----------
        V : float or array_like
            Armature voltage [V].

        Returns
        -------
        float or ndarray
            Stall current [A].

        Examples
        --------
        >>> DCMotor(R=2.0, L=0.0, Kt=0.05, J=1e-5, B=0.0).stall_current(12.0)
        6.0
        """
        return _scaled(V, 1.0 / self.R)

    def stall_torque(self, V):
        """Return the torque with the rotor held still at supply voltage ``V``: ``Kt V / R`` [N m].

        Parameters
        ----------
        V : float or array_like
            Armature voltage [V].

        Returns
        -------
        float or ndarray
            Stall torque, N m. No back-emf (the rotor does not turn) and no viscous torque.

        Examples
        --------
        >>> round(DCMotor(R=2.0, L=0.0, Kt=0.05, J=1e-5, B=1e-6).stall_torque(12.0), 6)
        0.3
        """
        return self.Kt * self.stall_current(V)

    def no_load_speed(self, V):
        """Return the steady speed with no external load at voltage ``V`` [rad/s].

        The rotor's own viscous friction is the only load: ``Kt V / (R B + Kt Kb)``, which is
        ``V / Kb`` for a frictionless rotor.

        Parameters
        ----------
        V : float or array_like
            Armature voltage [V].

        Returns
        -------
        float or ndarray
            Speed [rad/s].

        Examples
        --------
        >>> round(DCMotor(R=2.0, L=0.0, Kt=0.05, J=1e-5, B=0.0).no_load_speed(12.0), 6)
        240.0
        """
        gain = self.Kt / (self.R * self.B + self.Kt * self.Kb)
        return _scaled(V, gain)

    def torque_speed_line(self, V, omega):
        """Return the steady torque the shaft delivers to a load while turning at ``omega``.

        ``tau = Kt (V - Kb omega) / R - B omega``: a straight line from the stall torque at
        ``omega = 0`` down to zero at the no-load speed.

        Parameters
        ----------
        V : float
            Armature voltage [V].
        omega : float or array_like
            Shaft speed [rad/s].

        Returns
        -------
        float or ndarray
            Torque available to the load [N m] (negative beyond the no-load speed: the load
            would have to drive the motor).

        Examples
        --------
        >>> m = DCMotor(R=2.0, L=0.0, Kt=0.05, J=1e-5, B=1e-6)
        >>> round(float(m.torque_speed_line(12.0, m.no_load_speed(12.0))), 12)
        0.0
        """
        w = np.asarray(omega, dtype=float)
        tau = self.Kt * (float(V) - self.Kb * w) / self.R - self.B * w
        return tau if np.ndim(omega) else float(tau)

    def max_mechanical_power(self, V):
        """Return the largest steady shaft power at voltage ``V`` [W], reached at half the no-load speed.

        The delivered power ``tau(omega) omega`` is a downward parabola along the
        torque-speed line, so its peak is stall torque times no-load speed over four.

        Parameters
        ----------
        V : float
            Armature voltage [V].

        Returns
        -------
        float
            Peak mechanical power [W].

        Examples
        --------
        >>> m = DCMotor(R=2.0, L=0.0, Kt=0.05, J=1e-5, B=0.0)
        >>> round(m.max_mechanical_power(12.0), 6)
        18.0
        """
        return float(self.stall_torque(V) * self.no_load_speed(V) / 4.0)

    # -- time constants ------------------------------------------------------------------------
    @property
    def electrical_time_constant(self):
        """``L / R`` [s]: how fast the current settles with the rotor held still.

        Examples
        --------
        >>> DCMotor(R=2.0, L=1e-3, Kt=0.05, J=1e-5, B=0.0).electrical_time_constant
        0.0005
        """
        return self.L / self.R

    @property
    def mechanical_time_constant(self):
        """``J R / (Kt Kb + R B)`` [s]: the speed's time constant when inductance is ignored.

        Examples
        --------
        >>> round(DCMotor(R=2.0, L=0.0, Kt=0.05, J=1e-5, B=0.0).mechanical_time_constant, 9)
        0.008
        """
        return self.J * self.R / (self.Kt * self.Kb + self.R * self.B)


def power_balance():
    """Derive ``Kt = Kb`` with sympy from the motor's steady power balance.

    The rotor delivers ``tau * w = Kt I w``; the supply gives ``V I`` with
    ``V = I R + Kb w`` (inductance is irrelevant in steady state); the resistor turns ``I**2 R``
    into heat. Requiring *mechanical power = electrical power - losses* for every current and
    speed leaves one unknown, ``Kt``.

    Returns
    -------
    dict
        ``"symbols"``: the sympy symbols ``(I, w, R, Kt, Kb)``;
        ``"balance"``: the equation ``Kt I w = V I - I**2 R`` after substituting the loop
        equation (a :class:`sympy.Eq`);
        ``"Kt"``: the torque constant solved from it.

    Examples
    --------
    >>> pb = power_balance()
    >>> pb["Kt"]
    K_b
    """
    import sympy  # here, not at the top: the graders of the labs using this module do no algebra

    I, w, R, Kt, Kb = sympy.symbols("I omega R K_t K_b", positive=True)
    V = I * R + Kb * w                     # armature loop in steady state (eq. 6.24)
    balance = sympy.Eq(Kt * I * w, sympy.expand(V * I - I**2 * R))
    (kt,) = sympy.solve(balance, Kt)
    return {"symbols": (I, w, R, Kt, Kb), "balance": balance, "Kt": kt}
