"""The one-degree-of-freedom direct-drive arm under proportional position control.

An amplifier of gain ``A`` turns the position error into motor torque, ``tau = A e``; the torque
accelerates the armature inertia ``J`` against a viscous load ``B``: ``tau = J th'' + B th'``. In
operator form ``(J D^2 + B D) th = A e``, so the forward path is ``G = K / (D (D + a))`` with
``K = A/J`` and ``a = B/J``, and with unity feedback the loop is ``K / (D (D + a) + K)``: a second-
order system with natural frequency ``sqrt(K)`` and damping ratio ``a / (2 sqrt(K))``.

The step metrics here are *measured* on a sampled response (so they hold for any response, not
only the ideal second-order one); the textbook metric formulas live in the test-suite as a
cross-check. The response itself is the exact solution of the second-order loop, evaluated on the
whole time grid at once (a grader computes it for every student, and python-control's simulation
costs about 0.1 s a call); the tests compare it with ``control.step_response``.
"""
from __future__ import annotations

import dataclasses
import math

import control
import numpy as np

from course.models import closed_loop as _cl
from course.models.timeresp import TimeResponse

__all__ = [
    "CLASSIFY_TOLERANCE",
    "StepMetrics",
    "step_metrics",
    "damping_for_overshoot",
    "overshoot_for_damping",
    "DirectDriveArm",
]

#: Relative tolerance on the damping ratio within which a loop counts as critically damped:
#: ``|zeta - 1| <= CLASSIFY_TOLERANCE``. Exact equality would make the class of a loop designed
#: for zeta = 1 depend on the last bit of a floating-point division.
CLASSIFY_TOLERANCE = 1e-6


@dataclasses.dataclass(frozen=True)
class StepMetrics:
    """Step-response figures of merit.

    Attributes
    ----------
    rise_time : float
        Time from 10 % to 90 % of the final value [s].
    overshoot : float
        Peak above the final value, in percent of the final value (0 when the response never exceeds it).
    settling_time : float
        Time after which the response stays within 2 % of the final value [s].
    peak_time : float
        Time of the largest value [s].
    final_value : float
        The steady-state value the other metrics refer to.

    Examples
    --------
    >>> m = StepMetrics(rise_time=1.2, overshoot=16.3, settling_time=5.0, peak_time=2.4, final_value=1.0)
    >>> m.overshoot, m.as_dict()["peak_time"]
    (16.3, 2.4)
    """

    rise_time: float
    overshoot: float
    settling_time: float
    peak_time: float
    final_value: float

    def as_dict(self):
        """Return the metrics as a plain ``dict`` (what the labs return).

        Returns
        -------
        dict of str to float
            Field name to value, in field order.

        Examples
        --------
        >>> sorted(StepMetrics(1.0, 0.0, 2.0, 3.0, 1.0).as_dict())
        ['final_value', 'overshoot', 'peak_time', 'rise_time', 'settling_time']
        """
        return dataclasses.asdict(self)


def _crossing_time(t, y, level):
    """First time ``y`` reaches ``level`` (linear interpolation between samples)."""
    above = np.flatnonzero(y >= level)
    if above.size == 0:
        return math.nan
    i = above[0]
    if i == 0:
        return float(t[0])
    return float(t[i - 1] + (level - y[i - 1]) * (t[i] - t[i - 1]) / (y[i] - y[i - 1]))


def step_metrics(t, y, final_value=None, band=0.02):
    """Measure rise time (10-90 %), overshoot [%] and settling time from a sampled step response.

    Parameters
    ----------
    t, y : array_like
        Sample times (increasing, seconds) and response values of a step response that starts at 0.
    final_value : float, optional
        The steady-state value; by default the last sample. Must be positive.
    band : float, optional
        Settling band as a fraction of the final value (0.02 = 2 %).

    Returns
    -------
    StepMetrics

    Notes
    -----
    Crossing times are interpolated linearly between samples. The settling time is the end of the
    last sample interval in which the response is outside the band, interpolated to the band edge;
    it is meaningful only when the record is long enough for the response to have settled.

    Examples
    --------
    A first-order lag 1 - exp(-t) rises from 10 % to 90 % in ln 9 seconds:

    >>> t = np.linspace(0, 20, 20001)
    >>> m = step_metrics(t, 1 - np.exp(-t), final_value=1.0)
    >>> round(m.rise_time, 3), round(m.overshoot, 3), round(m.settling_time, 2)
    (2.197, 0.0, 3.91)
    """
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    if t.shape != y.shape or t.ndim != 1 or t.size < 2:
        raise ValueError(f"expected t and y as 1-D arrays of equal length >= 2, got shapes {t.shape} and {y.shape}")
    yss = float(y[-1] if final_value is None else final_value)
    if not yss > 0:
        raise ValueError(f"expected a positive final value, got {yss}")
    rise = _crossing_time(t, y, 0.9 * yss) - _crossing_time(t, y, 0.1 * yss)
    k = int(np.argmax(y))
    overshoot = max(0.0, (float(y[k]) - yss) / yss * 100.0)
    outside = np.flatnonzero(np.abs(y - yss) > band * yss)
    if outside.size == 0:
        settling = float(t[0])
    elif outside[-1] == y.size - 1:
        settling = math.inf  # still outside the band at the end of the record
    else:
        i = outside[-1]
        edge = yss + math.copysign(band * yss, y[i] - yss)
        settling = float(t[i] + (edge - y[i]) * (t[i + 1] - t[i]) / (y[i + 1] - y[i]))
    return StepMetrics(rise_time=float(rise), overshoot=overshoot, settling_time=settling,
                       peak_time=float(t[k]), final_value=yss)


def overshoot_for_damping(zeta):
    """Return the percent overshoot of the ideal second-order step response for damping ratio ``zeta``.

    ``100 exp(-pi zeta / sqrt(1 - zeta^2))`` for ``0 <= zeta < 1``; 0 for ``zeta >= 1``.

    Parameters
    ----------
    zeta : float
        Damping ratio, ``>= 0``.

    Returns
    -------
    float
        Overshoot in percent of the final value.

    Raises
    ------
    ValueError
        If ``zeta`` is negative.

    Examples
    --------
    >>> round(overshoot_for_damping(0.5), 3)
    16.303
    """
    if zeta < 0:
        raise ValueError(f"expected a damping ratio >= 0, got {zeta}")
    if zeta >= 1:
        return 0.0
    return 100.0 * math.exp(-math.pi * zeta / math.sqrt(1.0 - zeta**2))


def damping_for_overshoot(overshoot):
    """Return the damping ratio whose ideal second-order step response overshoots by ``overshoot`` percent.

    Inverts :func:`overshoot_for_damping`: with ``L = ln(overshoot/100)``,
    ``zeta = -L / sqrt(pi^2 + L^2)``.

    Parameters
    ----------
    overshoot : float
        Requested overshoot in percent, ``0 < overshoot < 100``.

    Returns
    -------
    float

    Examples
    --------
    >>> round(damping_for_overshoot(overshoot_for_damping(0.3)), 12)
    0.3
    """
    if not 0 < overshoot < 100:
        raise ValueError(f"expected an overshoot in percent between 0 and 100 (exclusive), got {overshoot}")
    log = math.log(overshoot / 100.0)
    return -log / math.sqrt(math.pi**2 + log**2)


@dataclasses.dataclass(frozen=True)
class DirectDriveArm:
    """The direct-drive arm: amplifier gain ``A``, armature inertia ``J``, viscous damping ``B``.

    Parameters
    ----------
    A : float
        Amplifier gain, torque per radian of position error [N m/rad], > 0.
    J : float
        Armature inertia [kg m^2], > 0.
    B : float
        Viscous damping [N m s/rad], >= 0.

    Examples
    --------
    The notes' example, K = A/J = 1 and a = B/J = 2:

    >>> arm = DirectDriveArm(A=1.0, J=1.0, B=2.0)
    >>> arm.K, arm.a, arm.natural_frequency, arm.damping_ratio
    (1.0, 2.0, 1.0, 1.0)
    >>> arm.classify()
    'critically damped'
    """

    A: float
    J: float
    B: float

    def __post_init__(self):
        if not self.J > 0:
            raise ValueError(f"expected an inertia J > 0, got {self.J}")
        if not self.A > 0:
            raise ValueError(f"expected an amplifier gain A > 0, got {self.A}")
        if not self.B >= 0:
            raise ValueError(f"expected a damping B >= 0, got {self.B}")

    @classmethod
    def from_K_a(cls, K, a, J=1.0):
        """Build the arm from the loop constants ``K = A/J`` and ``a = B/J`` (inertia ``J``).

        Parameters
        ----------
        K : float
            Loop gain ``A/J`` in 1/s^2.
        a : float
            Damping per unit inertia ``B/J`` in 1/s.
        J : float, optional
            Armature inertia in kg m^2 (1 by default).

        Returns
        -------
        DirectDriveArm
            The arm with ``A = K J`` and ``B = a J``.

        Examples
        --------
        >>> DirectDriveArm.from_K_a(4.0, 1.0, J=0.5)
        DirectDriveArm(A=2.0, J=0.5, B=0.5)
        """
        return cls(A=K * J, J=J, B=a * J)

    @property
    def K(self):
        """Loop gain ``A/J`` (1/s^2)."""
        return self.A / self.J

    @property
    def a(self):
        """Damping per unit inertia ``B/J`` [1/s]."""
        return self.B / self.J

    @property
    def natural_frequency(self):
        """Undamped natural frequency ``sqrt(K)`` [rad/s]."""
        return math.sqrt(self.K)

    @property
    def damping_ratio(self):
        """Damping ratio ``a / (2 sqrt(K))`` (dimensionless)."""
        return self.a / (2.0 * math.sqrt(self.K))

    def open_loop(self):
        """Return the forward path ``G(s) = K / (s (s + a))`` from error to position.

        Returns
        -------
        control.TransferFunction
            ``K / (s^2 + a s)``.

        Examples
        --------
        >>> DirectDriveArm(1.0, 1.0, 2.0).open_loop().den[0][0].tolist()
        [1.0, 2.0, 0.0]
        """
        return control.tf([self.K], [1.0, self.a, 0.0])

    def closed_loop(self):
        """Return ``theta_act/theta_ref = K / (s^2 + a s + K)`` (unity feedback).

        Returns
        -------
        control.TransferFunction
            Reference-to-position transfer function.

        Examples
        --------
        >>> DirectDriveArm(1.0, 1.0, 2.0).closed_loop().den[0][0].tolist()
        [1.0, 2.0, 1.0]
        """
        return _cl.closed_loop(self.open_loop(), 1)

    def characteristic_polynomial(self):
        """Return ``[1, a, K]``, the coefficients of ``s^2 + a s + K``.

        Returns
        -------
        numpy.ndarray, shape (3,)
            Coefficients, highest power first.

        Examples
        --------
        >>> DirectDriveArm(2.0, 0.5, 1.0).characteristic_polynomial().tolist()
        [1.0, 2.0, 4.0]
        """
        return _cl.characteristic_polynomial(self.open_loop(), 1)

    def poles(self):
        """Return the closed-loop poles, rightmost first.

        Returns
        -------
        numpy.ndarray, shape (2,), complex
            The roots of ``s^2 + a s + K`` in rad/s, ordered by decreasing real part.

        Examples
        --------
        >>> DirectDriveArm(2.0, 1.0, 3.0).poles().real.round(6).tolist()
        [-1.0, -2.0]
        """
        return _cl.closed_loop_poles(self.open_loop(), 1)

    def classify(self, tol=CLASSIFY_TOLERANCE):
        """Return ``"underdamped"``, ``"critically damped"`` or ``"overdamped"``.

        Parameters
        ----------
        tol : float, optional
            ``|zeta - 1| <= tol`` counts as critically damped (default :data:`CLASSIFY_TOLERANCE`).

        Returns
        -------
        str
            The damping class, decided from the damping ratio with tolerance ``tol``.

        Examples
        --------
        >>> [DirectDriveArm.from_K_a(K, 2.0).classify() for K in (4.0, 1.0, 0.5)]
        ['underdamped', 'critically damped', 'overdamped']
        """
        zeta = self.damping_ratio
        if abs(zeta - 1.0) <= tol:
            return "critically damped"
        return "underdamped" if zeta < 1.0 else "overdamped"

    def _slowest_decay(self):
        """Decay rate [1/s] of the slowest closed-loop mode, from the roots of s^2 + a s + K."""
        sigma, q = self.a / 2.0, self.K - (self.a / 2.0) ** 2
        if q >= 0:
            return sigma
        # the slower real root, written without the cancellation of sigma - sqrt(sigma^2 - K)
        return self.K / (sigma + math.sqrt(-q))

    def _horizon(self):
        # Long enough for the slowest mode to decay well inside 2 %: e^-12 ~ 6e-6 of its start.
        slowest = self._slowest_decay()
        if slowest <= 0:
            raise ValueError("an undamped arm (B = 0) never settles; step metrics are undefined")
        return 12.0 / slowest

    def step_response(self, t_final=None, n=20001):
        """Return the closed-loop response to a unit step of the reference on ``n`` equally spaced samples.

        The response of ``K / (s^2 + a s + K)`` is evaluated in closed form,
        ``1 - exp(-sigma t) (C(t) + sigma S(t))`` with ``sigma = a/2`` and, for ``q = K - sigma^2``,
        ``C = cos(sqrt(q) t)``, ``S = sin(sqrt(q) t)/sqrt(q)`` (underdamped), their hyperbolic
        counterparts (overdamped) or ``C = 1``, ``S = t`` (critical); these are continuous in ``q``,
        so loops within rounding of critical damping are computed as accurately as any other.

        Parameters
        ----------
        t_final : float, optional
            End of the record [s]; by default long enough for the slowest pole to settle.
        n : int, optional
            Number of equally spaced samples.

        Returns
        -------
        TimeResponse
            Unpacks as ``t, y``: time [s] and position [rad per rad of reference].

        Examples
        --------
        >>> t, y = DirectDriveArm(1.0, 1.0, 2.0).step_response(t_final=10.0, n=11)
        >>> round(float(y[-1]), 4)
        0.9995
        """
        t_final = self._horizon() if t_final is None else float(t_final)
        t = np.linspace(0.0, t_final, int(n))
        K, sigma = self.K, self.a / 2.0
        q = K - sigma**2
        if q > 0:
            w = math.sqrt(q)
            y = 1.0 - np.exp(-sigma * t) * (np.cos(w * t) + sigma * np.sin(w * t) / w)
        elif q == 0:
            y = 1.0 - np.exp(-sigma * t) * (1.0 + sigma * t)
        else:
            r = math.sqrt(-q)
            if r * t_final < 1.0:
                # near critical damping: sinh(r t)/r keeps its precision, and sigma t cannot overflow here
                y = 1.0 - np.exp(-sigma * t) * (np.cosh(r * t) + sigma * np.sinh(r * t) / r)
            else:
                # two real modes, each exponent negative (no overflow however heavy the damping)
                slow, fast = np.exp(-K / (sigma + r) * t), np.exp(-(sigma + r) * t)
                y = 1.0 - ((slow + fast) / 2.0 + sigma * (slow - fast) / (2.0 * r))
        return TimeResponse(t, y)

    def step_metrics(self, n=20001):
        """Measure rise time (10-90 %), overshoot [%] and 2 % settling time on the sampled step response.

        The response comes from :meth:`step_response` on ``n`` samples; the final value is the
        loop's DC gain (1: the integrator in ``G`` removes the steady-state error).

        Parameters
        ----------
        n : int, optional
            Number of samples of the simulated response.

        Returns
        -------
        StepMetrics

        Examples
        --------
        >>> m = DirectDriveArm.from_K_a(4.0, 2.0).step_metrics()
        >>> round(m.overshoot, 2)
        16.3
        """
        t, y = self.step_response(n=n)
        return step_metrics(t, y, final_value=1.0)  # K / (0 + 0 + K): the DC gain of the loop is exactly 1

    def gain_for_overshoot(self, overshoot):
        """Return the amplifier gain ``A`` that gives a step overshoot of ``overshoot`` percent.

        ``a`` is fixed by ``J`` and ``B``; the damping ratio ``zeta`` that produces the overshoot
        (:func:`damping_for_overshoot`) fixes ``K = (a / (2 zeta))^2`` and hence ``A = K J``.

        Parameters
        ----------
        overshoot : float
            Requested overshoot in percent, ``0 < overshoot < 100``.

        Returns
        -------
        float
            Amplifier gain [N m/rad].

        Examples
        --------
        >>> arm = DirectDriveArm(A=1.0, J=0.5, B=1.0)
        >>> A = arm.gain_for_overshoot(16.303)
        >>> round(DirectDriveArm(A, arm.J, arm.B).damping_ratio, 4)
        0.5
        """
        if self.B == 0:
            raise ValueError("with B = 0 the arm is undamped for every gain; no gain gives a finite overshoot")
        zeta = damping_for_overshoot(overshoot)
        return (self.a / (2.0 * zeta)) ** 2 * self.J
