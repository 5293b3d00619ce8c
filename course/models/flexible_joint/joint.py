"""The fourth-order flexible joint, :class:`FlexibleJoint`: matrices, pole placement by identification, LQR.
"""
from __future__ import annotations

import dataclasses

import control as ct
import numpy as np

from course.models._linear import _as_gain_row, _closed_loop_matrix, _lqr_row, _propagate, _riccati, stable_interval
from course.models.flexible_joint.poles import (sort_poles, two_oscillator_coefficients,  # noqa: F401 (examples)
                                                two_oscillator_poles)
from course.models.sources import TABLE_12_1, TABLE_13_1_Q, TABLE_13_1_R  # noqa: F401 (examples)
from course.models.timeresp import TimeResponse

__all__ = [
    "FlexibleJoint",
]


@dataclasses.dataclass(frozen=True)
class FlexibleJoint:
    """Fourth-order flexible joint: link inertia ``m``, motor inertia ``b``, spring ``k``.

    Parameters
    ----------
    m : float
        Link inertia [kg m^2].
    b : float
        Motor inertia [kg m^2].
    k : float
        Spring stiffness [N m/rad].
    d_q : float
        Link viscous damping [N m s/rad].
    d_theta : float
        Motor viscous damping [N m s/rad].

    Examples
    --------
    >>> joint = FlexibleJoint.table_12_1()
    >>> joint.B.ravel()
    array([  0.,   0.,   0., 500.])
    >>> bool(np.allclose(joint.A @ [1, 0, 1, 0], 0))   # equal positions at rest: no spring torque
    True
    """

    m: float = TABLE_12_1["m"]
    b: float = TABLE_12_1["b"]
    k: float = TABLE_12_1["k"]
    d_q: float = TABLE_12_1["d_q"]
    d_theta: float = TABLE_12_1["d_theta"]

    def __post_init__(self):
        for name in ("m", "b", "k"):
            if not getattr(self, name) > 0:
                raise ValueError(f"{name} must be positive, got {getattr(self, name)!r}")

    # -- construction ---------------------------------------------------------------------
    @classmethod
    def table_12_1(cls, **changes):
        """The plant of the thesis's Table 12.1, optionally with some parameters changed.

        Parameters
        ----------
        **changes
            Parameters to override (``m``, ``b``, ``k``, ``d_q``, ``d_theta``), in the units of the class.

        Returns
        -------
        FlexibleJoint
            The Table 12.1 plant, with the changes applied.

        Examples
        --------
        >>> FlexibleJoint.table_12_1(k=0.6).k
        0.6
        """
        return cls(**{**TABLE_12_1, **changes})

    def with_parameters(self, **changes):
        """A copy with some parameters changed (for a plant that differs from the design model).

        Parameters
        ----------
        **changes
            Parameters to override (``m``, ``b``, ``k``, ``d_q``, ``d_theta``).

        Returns
        -------
        FlexibleJoint
            A new plant; this one is unchanged (the class is frozen).

        Examples
        --------
        >>> FlexibleJoint.table_12_1().with_parameters(d_q=0.0).d_q
        0.0
        """
        return dataclasses.replace(self, **changes)

    @property
    def parameters(self):
        """The parameters as a dict (keys as in :data:`TABLE_12_1`).

        Examples
        --------
        >>> FlexibleJoint.table_12_1().parameters == TABLE_12_1
        True
        """
        return dataclasses.asdict(self)

    # -- matrices ---------------------------------------------------------------------------
    @property
    def A(self):
        """State matrix for ``x = [q, q', theta, theta']`` (4 x 4).

        Examples
        --------
        >>> FlexibleJoint(m=1.0, b=2.0, k=4.0, d_q=0.0, d_theta=0.0).A[3]   # motor row: k/b, 0, -k/b, -d_theta/b
        array([ 2.,  0., -2., -0.])
        """
        m, b, k, d_q, d_t = self.m, self.b, self.k, self.d_q, self.d_theta
        return np.array([[0.0, 1.0, 0.0, 0.0],
                         [-k / m, -d_q / m, k / m, 0.0],
                         [0.0, 0.0, 0.0, 1.0],
                         [k / b, 0.0, -k / b, -d_t / b]])

    @property
    def B(self):
        """Input matrix (4 x 1): the torque acts on the motor, ``[0, 0, 0, 1/b]^T``.

        Examples
        --------
        >>> FlexibleJoint(b=0.5).B.shape
        (4, 1)
        """
        return np.array([[0.0], [0.0], [0.0], [1.0 / self.b]])

    def state_space(self):
        """Open-loop ``control.StateSpace`` with the full state as output.

        Returns
        -------
        control.StateSpace
            ``(A, B, I_4, 0)``: one torque input, the four states as outputs.

        Examples
        --------
        >>> FlexibleJoint.table_12_1().state_space().noutputs
        4
        """
        return ct.ss(self.A, self.B, np.eye(4), np.zeros((4, 1)))

    def open_loop_poles(self):
        """Eigenvalues of ``A`` (one is zero: the joint can rest at any angle).

        Returns
        -------
        numpy.ndarray of complex, shape (4,)
            Eigenvalues of ``A`` in rad/s, ordered by :func:`sort_poles`.

        Examples
        --------
        >>> float(abs(FlexibleJoint.table_12_1().open_loop_poles()[-1])) < 1e-9
        True
        """
        return sort_poles(np.linalg.eigvals(self.A))

    def closed_loop_A(self, K):
        """Closed-loop state matrix ``A - B K`` for the feedback ``u = -K x``.

        Parameters
        ----------
        K : array_like, 4 gains

        Returns
        -------
        numpy.ndarray, shape (4, 4)

        Examples
        --------
        >>> joint = FlexibleJoint.table_12_1()
        >>> bool(np.allclose(joint.closed_loop_A([0, 0, 0, 0]), joint.A))
        True
        """
        return _closed_loop_matrix(self.A, self.B, K)

    def closed_loop_poles(self, K):
        """Poles of this plant under ``u = -K x`` (sorted with :func:`sort_poles`).

        Parameters
        ----------
        K : array_like, 4 gains
            State-feedback gains of ``u = -K x``, for ``x = [q, q', theta, theta']``.

        Returns
        -------
        numpy.ndarray of complex, shape (4,)
            Eigenvalues of ``A - B K`` in rad/s.

        Examples
        --------
        >>> joint = FlexibleJoint.table_12_1()
        >>> bool(np.allclose(joint.closed_loop_poles(np.zeros(4)), joint.open_loop_poles()))   # no feedback
        True
        """
        return sort_poles(np.linalg.eigvals(self.closed_loop_A(K)))

    def real_plant_poles(self, K, **real_parameters):
        """Poles when the gains ``K`` designed on this model drive a plant with other parameters.

        Parameters
        ----------
        K : array_like, 4 gains
            Designed on this model (``u = -K x``).
        **real_parameters
            The parameters in which the real plant differs (``m, b, k, d_q, d_theta``).

        Returns
        -------
        numpy.ndarray of complex, shape (4,)

        Examples
        --------
        >>> joint = FlexibleJoint.table_12_1()
        >>> K = joint.pole_placement_gains(100, 30, 0.7, 0.7)
        >>> bool(joint.real_plant_poles(K, k=0.600).real.max() > 0)   # 0.8 % softer spring: unstable
        True
        """
        unknown = set(real_parameters) - set(TABLE_12_1)
        if unknown:
            raise ValueError(f"real-plant parameters must be among {sorted(TABLE_12_1)}, got {sorted(unknown)}")
        return self.with_parameters(**real_parameters).closed_loop_poles(K)

    def characteristic_coefficients(self, K):
        """Numeric ``[c0, c1, c2, c3]`` of ``det(sI - A + B K)`` (closed form of the sympy result).

        Parameters
        ----------
        K : array_like, 4 gains
            State-feedback gains of ``u = -K x``, for ``x = [q, q', theta, theta']``.

        Returns
        -------
        numpy.ndarray, shape (4,)
            ``c0..c3`` of the monic polynomial ``s^4 + c3 s^3 + c2 s^2 + c1 s + c0``, lowest power first.

        Examples
        --------
        >>> FlexibleJoint(m=1.0, b=1.0, k=1.0, d_q=0.0, d_theta=0.0).characteristic_coefficients([1, 0, 0, 0])
        array([1., 0., 2., 0.])
        """
        K1, K2, K3, K4 = _as_gain_row(K, 4)
        m, b, k, d_q, d_t = self.m, self.b, self.k, self.d_q, self.d_theta
        mb = m * b
        return np.array([k * (K1 + K3) / mb,
                         (k * (K2 + K4) + d_q * K3 + k * (d_q + d_t)) / mb,
                         (m * K3 + d_q * K4 + k * (m + b) + d_q * d_t) / mb,
                         (m * K4 + b * d_q + m * d_t) / mb])

    # -- pole placement by identification ---------------------------------------------------
    def identification_system(self, omega1, omega2, xi1, xi2):
        """The linear system ``J K = mu`` whose solution places the poles on two oscillators.

        The closed-loop coefficients are affine in the gains, ``c(K) = J K + c(0)``; matching them to
        the target coefficients ``c*`` gives ``mu = c* - c(0)``.

        Parameters
        ----------
        omega1, omega2 : float
            Natural frequencies of the target oscillators [rad/s].
        xi1, xi2 : float
            Damping ratios of the target oscillators.

        Returns
        -------
        J : numpy.ndarray, shape (4, 4)
            Upper-triangular, ``det J = k^2 / (m^2 b^4)``.
        mu : numpy.ndarray, shape (4,)

        Examples
        --------
        >>> joint = FlexibleJoint(m=1.0, b=1.0, k=1.0, d_q=0.0, d_theta=0.0)
        >>> J, mu = joint.identification_system(1.0, 1.0, 1.0, 1.0)
        >>> float(np.linalg.det(J))
        1.0
        """
        m, b, k, d_q = self.m, self.b, self.k, self.d_q
        J = (k / (m * b)) * np.array([[1.0, 0.0, 1.0, 0.0],
                                      [0.0, 1.0, d_q / k, 1.0],
                                      [0.0, 0.0, m / k, d_q / k],
                                      [0.0, 0.0, 0.0, m / k]])
        mu = two_oscillator_coefficients(omega1, omega2, xi1, xi2) - self.characteristic_coefficients(np.zeros(4))
        return J, mu

    def pole_placement_gains(self, omega1, omega2, xi1, xi2):
        """Gains that make the closed loop behave like two damped harmonic oscillators.

        Solves :meth:`identification_system` for ``K`` (``u = -K x``).

        Parameters
        ----------
        omega1, omega2 : float
            Natural frequencies of the target oscillators [rad/s].
        xi1, xi2 : float
            Damping ratios of the target oscillators.

        Returns
        -------
        numpy.ndarray, shape (4,)

        Examples
        --------
        >>> joint = FlexibleJoint.table_12_1()
        >>> K = joint.pole_placement_gains(100, 30, 0.7, 0.7)
        >>> bool(np.allclose(joint.closed_loop_poles(K), two_oscillator_poles(100, 30, 0.7, 0.7)))
        True
        """
        J, mu = self.identification_system(omega1, omega2, xi1, xi2)
        return np.linalg.solve(J, mu)

    # -- LQR --------------------------------------------------------------------------------
    def lqr_gains(self, Q, R):
        """Optimal gains of the infinite-horizon LQR, ``u = -K x`` (python-control's ``lqr``).

        Parameters
        ----------
        Q : array_like, shape (4, 4)
            State cost (symmetric, positive semi-definite).
        R : float or array_like, shape (1, 1)
            Input cost (positive).

        Returns
        -------
        numpy.ndarray, shape (4,)

        Examples
        --------
        >>> joint = FlexibleJoint.table_12_1()
        >>> K = joint.lqr_gains(TABLE_13_1_Q, TABLE_13_1_R)
        >>> bool(np.all(joint.closed_loop_poles(K).real < 0))
        True
        """
        return _lqr_row(self.A, self.B, Q, R)

    def riccati_solution(self, Q, R):
        """The stabilising solution ``S`` of ``S A + A^T S - S B R^-1 B^T S + Q = 0`` (scipy).

        Parameters
        ----------
        Q : array_like, shape (4, 4)
            State cost (symmetric, positive semi-definite).
        R : float or array_like, shape (1, 1)
            Input cost (positive).

        Returns
        -------
        numpy.ndarray, shape (4, 4)
            The symmetric positive-definite solution ``S``; the LQR gain is ``R^-1 B^T S``.

        Examples
        --------
        >>> joint = FlexibleJoint.table_12_1()
        >>> S = joint.riccati_solution(TABLE_13_1_Q, TABLE_13_1_R)
        >>> bool(np.allclose(S, S.T) and np.all(np.linalg.eigvalsh(S) > 0))
        True
        """
        return _riccati(self.A, self.B, Q, R)

    def riccati_residual(self, S, Q, R):
        """Left-hand side of the algebraic Riccati equation for a candidate ``S`` (zero at the solution).

        Parameters
        ----------
        S : array_like, shape (4, 4)
            Candidate solution.
        Q : array_like, shape (4, 4)
            State cost.
        R : float or array_like, shape (1, 1)
            Input cost.

        Returns
        -------
        numpy.ndarray, shape (4, 4)
            ``S A + A^T S - S B R^-1 B^T S + Q``.

        Examples
        --------
        >>> joint = FlexibleJoint(m=1.0, b=1.0, k=1.0, d_q=0.1, d_theta=0.1)
        >>> S = joint.riccati_solution(np.eye(4), 1.0)
        >>> bool(np.abs(joint.riccati_residual(S, np.eye(4), 1.0)).max() < 1e-9)
        True
        """
        S = np.asarray(S, dtype=float)
        Rinv = 1.0 / float(np.squeeze(R))
        return S @ self.A + self.A.T @ S - Rinv * S @ self.B @ self.B.T @ S + np.asarray(Q, dtype=float)

    # -- responses --------------------------------------------------------------------------
    def setpoint_response(self, K, q_des, t, plant=None):
        """Response to a set point ``q_des`` for link and motor under ``u = -K (x - x_des)``.

        At rest with both positions at ``q_des`` the spring is relaxed, so no feedforward is needed.

        Parameters
        ----------
        K : array_like, 4 gains
        q_des : float
            Desired position [rad].
        t : array_like
            Time points [s], increasing, starting at 0.
        plant : FlexibleJoint, optional
            The real plant when it differs from this design model.

        Returns
        -------
        TimeResponse
            Unpacks as ``t, y``: time [s] and link position ``q`` [rad]; ``x``, shape (len(t), 4),
            holds the states ``[q, q', theta, theta']`` [rad, rad/s, rad, rad/s], ``u``, shape
            (len(t),), the motor torque [N m].

        Examples
        --------
        >>> joint = FlexibleJoint.table_12_1()
        >>> K = joint.lqr_gains(TABLE_13_1_Q, 1.0)
        >>> resp = joint.setpoint_response(K, 1.0, np.linspace(0, 1.0, 201))
        >>> round(float(resp.x[-1, 0]), 3), abs(round(float(resp.u[-1]), 3))
        (1.0, 0.0)
        """
        plant = self if plant is None else plant
        K = _as_gain_row(K, 4)
        t = np.asarray(t, dtype=float).reshape(-1)
        x_des = np.array([q_des, 0.0, q_des, 0.0])
        e0 = -x_des  # error x - x_des starts at -x_des; the error obeys the closed-loop dynamics
        errors = _propagate(plant.closed_loop_A(K), e0, t)
        x = errors + x_des
        u = -errors @ K
        return TimeResponse(t, x[:, 0], x=x, u=u)

    def root_locus(self, K, parameter, values):
        """Closed-loop poles as one plant parameter sweeps ``values``, the gains held at ``K``.

        Parameters
        ----------
        K : array_like, 4 gains, or None
            The controller; None gives the open-loop poles.
        parameter : {"m", "b", "k", "d_q", "d_theta"}
        values : array_like
            Values of that parameter for the real plant.

        Returns
        -------
        numpy.ndarray of complex, shape (len(values), 4)
            Row i holds the sorted poles for ``values[i]``.

        Examples
        --------
        >>> joint = FlexibleJoint.table_12_1()
        >>> joint.root_locus(None, "k", [0.5, 0.6]).shape
        (2, 4)
        """
        if parameter not in TABLE_12_1:
            raise ValueError(f"parameter must be one of {sorted(TABLE_12_1)}, got {parameter!r}")
        K = np.zeros(4) if K is None else _as_gain_row(K, 4)
        rows = [self.with_parameters(**{parameter: float(v)}).closed_loop_poles(K) for v in values]
        return np.array(rows)


    def stable_interval(self, K, parameter="k", bounds=None, rtol=1e-9):
        """The interval of one plant parameter, around its value here, over which the gains ``K`` keep the loop stable.

        Walks outward from the current value in doubling steps (the first step is ``rtol`` times the value)
        until a value is unstable or ``bounds`` is reached, then bisects to the edge. The interval is the
        connected stable set containing the current value, resolved to ``rtol`` times the value (an unstable
        gap narrower than a step could be jumped over; the doubling starts tiny, so only far from the value).

        Parameters
        ----------
        K : array_like, 4 gains
            The controller, ``u = -K x``.
        parameter : {"m", "b", "k", "d_q", "d_theta"}, optional
            The parameter of the real plant that drifts.
        bounds : (float, float), optional
            Search no further than these values (default: 1e-3 and 1e3 times the current value).
        rtol : float, optional
            Resolution of the edges, relative to the current value.

        Returns
        -------
        (float, float) or None
            The edges (an edge equals a bound when the loop is still stable there), or None when the loop is
            unstable at the current value itself.

        Examples
        --------
        >>> joint = FlexibleJoint.table_12_1()
        >>> K = joint.pole_placement_gains(100.0, 30.0, 0.7, 0.7)
        >>> lo, hi = joint.stable_interval(K)
        >>> bool(lo < joint.k < hi), bool(hi - lo < 1e-3 * joint.k)
        (True, True)
        """
        if parameter not in TABLE_12_1:
            raise ValueError(f"parameter must be one of {sorted(TABLE_12_1)}, got {parameter!r}")
        K = _as_gain_row(K, 4)
        value = float(getattr(self, parameter))
        lo_bound, hi_bound = bounds if bounds is not None else (1e-3 * value, 1e3 * value)
        if not lo_bound < value < hi_bound:
            raise ValueError(f"bounds {bounds} must contain the current {parameter} = {value}")

        def stable(v):
            return bool(self.with_parameters(**{parameter: float(v)}).closed_loop_poles(K).real.max() < 0)

        return stable_interval(stable, value, (lo_bound, hi_bound), rtol=rtol)
