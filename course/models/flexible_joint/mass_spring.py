"""The second-order mass-spring-damper that introduces pole placement and LQR: :class:`MassSpringDamper`.
"""
from __future__ import annotations

import dataclasses

import numpy as np

from course.models._linear import _as_gain_row, _closed_loop_matrix, _lqr_row, _propagate, _riccati
from course.models.flexible_joint.poles import sort_poles
from course.models.timeresp import TimeResponse

__all__ = [
    "MassSpringDamper",
]


@dataclasses.dataclass(frozen=True)
class MassSpringDamper:
    """Second-order mass-spring-damper ``m x'' = -d x' - k x + u``, state ``[x, x']``.

    Parameters
    ----------
    m : float
        Mass [kg].
    k : float
        Spring constant [N/m].
    d : float
        Viscous damping [N s/m].

    Examples
    --------
    >>> MassSpringDamper(m=2.0, k=8.0, d=0.0).natural_frequency()
    2.0
    """

    m: float = 1.0
    k: float = 1.0
    d: float = 0.1

    @property
    def A(self):
        """State matrix (2 x 2).

        Examples
        --------
        >>> MassSpringDamper(m=2.0, k=4.0, d=1.0).A
        array([[ 0. ,  1. ],
               [-2. , -0.5]])
        """
        return np.array([[0.0, 1.0], [-self.k / self.m, -self.d / self.m]])

    @property
    def B(self):
        """Input matrix (2 x 1).

        Examples
        --------
        >>> MassSpringDamper(m=2.0).B.ravel()
        array([0. , 0.5])
        """
        return np.array([[0.0], [1.0 / self.m]])

    def natural_frequency(self):
        """Undamped natural frequency of the uncontrolled system, sqrt(k/m) [rad/s].

        Returns
        -------
        float
            ``sqrt(k/m)`` in rad/s.

        Examples
        --------
        >>> MassSpringDamper(m=1.0, k=9.0).natural_frequency()
        3.0
        """
        return float(np.sqrt(self.k / self.m))

    def damping_ratio(self):
        """Damping ratio of the uncontrolled system, d / (2 sqrt(k m)).

        Returns
        -------
        float
            ``d / (2 sqrt(k m))``, dimensionless.

        Examples
        --------
        >>> MassSpringDamper(m=1.0, k=4.0, d=2.0).damping_ratio()
        0.5
        """
        return float(self.d / (2.0 * np.sqrt(self.k * self.m)))

    def pole_placement_gains(self, omega0, xi):
        """Gains ``(alpha, beta)`` of ``u = -alpha x - beta x'`` that give an oscillator (omega0, xi).

        Matching ``x'' + (d + beta)/m x' + (k + alpha)/m x`` with ``x'' + 2 xi omega0 x' + omega0^2 x``.

        Parameters
        ----------
        omega0 : float
            Target natural frequency [rad/s].
        xi : float
            Target damping ratio.

        Returns
        -------
        numpy.ndarray
            ``[alpha, beta] = [m omega0^2 - k, 2 m xi omega0 - d]`` -- this is ``K`` of ``u = -K x``.

        Examples
        --------
        >>> MassSpringDamper(m=1.0, k=1.0, d=0.5).pole_placement_gains(2.0, 0.5)
        array([3. , 1.5])
        """
        return np.array([self.m * omega0 ** 2 - self.k, 2.0 * self.m * xi * omega0 - self.d])

    def closed_loop_A(self, K):
        """``A - B K`` for ``u = -K x``.

        Parameters
        ----------
        K : array_like, 2 gains
            Gains of ``u = -K x`` on position [N/m] and velocity [N s/m].

        Returns
        -------
        numpy.ndarray, shape (2, 2)
            The closed-loop state matrix.

        Examples
        --------
        >>> MassSpringDamper(m=1.0, k=1.0, d=0.0).closed_loop_A([3.0, 2.0])
        array([[ 0.,  1.],
               [-4., -2.]])
        """
        return _closed_loop_matrix(self.A, self.B, K)

    def closed_loop_poles(self, K):
        """Sorted eigenvalues of :meth:`closed_loop_A`.

        Parameters
        ----------
        K : array_like, 2 gains
            Gains of ``u = -K x`` on position [N/m] and velocity [N s/m].

        Returns
        -------
        numpy.ndarray of complex, shape (2,)
            The closed-loop poles in rad/s, ordered by :func:`sort_poles`.

        Examples
        --------
        >>> MassSpringDamper(m=1.0, k=1.0, d=0.0).closed_loop_poles([0.0, 2.0]).real   # critically damped
        array([-1., -1.])
        """
        return sort_poles(np.linalg.eigvals(self.closed_loop_A(K)))

    def lqr_gains(self, Q, R):
        """LQR gains ``K`` (``u = -K x``) for state cost ``Q`` (2 x 2) and input cost ``R``.

        Parameters
        ----------
        Q : array_like, shape (2, 2)
            State cost (symmetric, positive semi-definite).
        R : float or array_like, shape (1, 1)
            Input cost (positive).

        Returns
        -------
        numpy.ndarray, shape (2,)
            The optimal gains ``K`` (python-control's ``lqr``).

        Examples
        --------
        >>> K = MassSpringDamper(m=1.0, k=0.0, d=0.0).lqr_gains(np.diag([1.0, 0.0]), 1.0)
        >>> K.round(6)                  # double integrator: K = [1, sqrt(2)]
        array([1.      , 1.414214])
        """
        return _lqr_row(self.A, self.B, Q, R)

    def riccati_solution(self, Q, R):
        """Stabilising solution of the algebraic Riccati equation (scipy).

        Parameters
        ----------
        Q : array_like, shape (2, 2)
            State cost (symmetric, positive semi-definite).
        R : float or array_like, shape (1, 1)
            Input cost (positive).

        Returns
        -------
        numpy.ndarray, shape (2, 2)
            The symmetric positive-definite solution ``S``.

        Examples
        --------
        >>> S = MassSpringDamper(m=1.0, k=0.0, d=0.0).riccati_solution(np.diag([1.0, 0.0]), 1.0)
        >>> S.round(6)                  # double integrator: S = [[sqrt 2, 1], [1, sqrt 2]]
        array([[1.414214, 1.      ],
               [1.      , 1.414214]])
        """
        return _riccati(self.A, self.B, Q, R)

    def initial_response(self, K, x0, t):
        """States and input from ``x0`` under ``u = -K x`` at the times ``t`` (exact, by expm).

        Parameters
        ----------
        K : array_like, 2 gains
        x0 : array_like, 2 values
            Initial position [m] and velocity [m/s].
        t : array_like
            Time points [s], increasing.

        Returns
        -------
        TimeResponse
            Unpacks as ``t, y``: time [s] and position [m]; ``x``, shape (len(t), 2), holds position
            [m] and velocity [m/s], ``u``, shape (len(t),), the force [N].

        Examples
        --------
        >>> resp = MassSpringDamper().initial_response([2.0, 0.0], [1.0, 0.0], [0.0, 1.0])
        >>> resp.x.shape, float(resp.u[0])
        ((2, 2), -2.0)
        """
        K = _as_gain_row(K, 2)
        t = np.asarray(t, dtype=float).reshape(-1)
        x = _propagate(self.closed_loop_A(K), np.asarray(x0, dtype=float), t)
        return TimeResponse(t, x[:, 0], x=x, u=-x @ K)
