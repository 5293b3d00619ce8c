"""Time and frequency responses of the controlled finger.

:func:`simulate` (scipy ``solve_ivp``, sample-and-hold control with a delay), :func:`frequency_response`
(the linearised loop) and :func:`sine_gain` (measured from a simulation).
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np
import scipy.integrate

from course.models.tendon_finger.control import FingerController, force_gains_for_bandwidth  # noqa: F401 (examples)
from course.models.tendon_finger.plant import CONTROL_DELAY, default_finger  # noqa: F401 (examples)
from course.models.tendon_finger.two_time_scale import closed_loop_matrix
from course.models.timeresp import TimeResponse

__all__ = [
    "simulate",
    "frequency_response",
    "sine_gain",
]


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


def _held_torque_rhs(finger, link_locked, q_locked=None):
    """``f(x, tau, out)``: writes the state derivative of :meth:`TendonFinger.accelerations` into ``out``.

    The same equations as :func:`_rhs` for a torque held over a sample, with the finger's arrays
    read once and no array allocated for the result (the sampled simulation makes about seven
    calls per sample). With ``link_locked`` the joints stay at ``q_locked`` and ``f`` writes only
    the motor rows: the rows of ``q`` and ``q'`` in ``out`` must hold zeros (the caller's buffer).
    """
    m, n = finger.m, finger.n
    mn = m + n
    r, P, law = finger.pulley, finger.coupling, finger.tendon
    B, d, c, v = finger.motor_inertia, finger.motor_viscous, finger.motor_coulomb, finger.coulomb_velocity
    M_inv, Dq = np.linalg.inv(finger.link_inertia), finger.link_viscous

    if link_locked:
        # the joints do not move, so the tendons' joint-side stretch P q is one constant
        Pq = P @ np.asarray(q_locked, float)

        def f(x, tau, out):
            theta_dot = x[mn:mn + m]
            out[:m] = theta_dot
            out[mn:mn + m] = (tau - r * law.force(r * x[:m] - Pq) - (d * theta_dot + c * np.tanh(theta_dot / v))) / B
        return f

    def f(x, tau, out):
        theta_dot, q_dot = x[mn:mn + m], x[mn + m:]
        force = law.force(r * x[:m] - P @ x[m:mn])
        out[:m] = theta_dot
        out[m:mn] = q_dot
        out[mn:mn + m] = (tau - r * force - (d * theta_dot + c * np.tanh(theta_dot / v))) / B
        out[mn + m:] = M_inv @ (P.T @ force - Dq * q_dot)
    return f


#: The Dormand-Prince 5(4) pair and step-size rules of scipy's ``RK45`` (the method ``solve_ivp`` uses by default).
_RK = scipy.integrate.RK45
_STAGES = _RK.n_stages
_A_ROWS = [np.array(_RK.A[s, :s]) for s in range(_STAGES)]
_B, _E = np.array(_RK.B), np.array(_RK.E)
_EXPONENT = -1.0 / (_RK.error_estimator_order + 1)
_SAFETY, _MIN_FACTOR, _MAX_FACTOR = 0.9, 0.2, 10.0


class _HoldStepper:
    """Steps the finger from sample to sample, each sample's torque held, as ``solve_ivp`` (RK45) does.

    ``solve_ivp(..., method="RK45", first_step=t1 - t0)`` per sample costs about 0.2 ms of set-up
    alone; :meth:`hold` takes the same steps (same tableau, error norm and step-size control, so the
    same numbers up to rounding) without it. A step that shrinks below scipy's smallest, or a state
    that stops being finite, raises instead of returning a truncated state.

    The derivative at the start of a sample is the previous sample's last stage (first-same-as-last)
    with the change of the held torque added: the torque enters the motor accelerations as
    ``tau / B`` and nothing else, so one of the seven evaluations per sample is saved.
    """

    def __init__(self, finger, link_locked, x0, rtol, atol):
        m, n = finger.m, finger.n
        self.f = _held_torque_rhs(finger, link_locked, np.asarray(x0, float)[m:m + n])
        self.motor_rows = slice(m + n, 2 * m + n)
        self.B = finger.motor_inertia
        self.rtol, self.atol = rtol, atol
        self.K = np.zeros((_STAGES + 1, 2 * (m + n)))   # zeros: a locked link's rows stay 0
        self.tau = None      # the torque K[-1] was evaluated with, at the state hold() last returned
        self.x = None
        self.h = None

    def hold(self, tau, x, t0, t1):
        """The state at ``t1`` of ``x' = f(x, tau)`` from ``x`` at ``t0``."""
        f, K, rtol, atol = self.f, self.K, self.rtol, self.atol
        if self.tau is not None and x is self.x:
            K[0] = K[-1]
            K[0, self.motor_rows] += (tau - self.tau) / self.B
        else:
            f(x, tau, K[0])
        root_size = math.sqrt(x.size)
        y, t = x, t0
        h_abs = t1 - t0
        while t < t1:
            min_step = 10 * abs(np.nextafter(t, np.inf) - t)
            h_abs = max(h_abs, min_step)
            rejected = False
            while True:
                if h_abs < min_step:
                    raise RuntimeError(f"the finger's integration step fell below {min_step:.3g} s at t = {t:.6g} s")
                t_new = min(t + h_abs, t1)
                h = t_new - t
                h_abs = abs(h)
                if h != self.h:     # the tableau times h, kept while the step stays the same (every sample)
                    self.h, self.hA, self.hB, self.hE = h, [row * h for row in _A_ROWS], _B * h, _E * h
                hA = self.hA
                for s in range(1, _STAGES):
                    f(y + hA[s] @ K[:s], tau, K[s])
                y_new = y + self.hB @ K[:-1]
                f(y_new, tau, K[-1])
                scale = atol + np.maximum(np.abs(y), np.abs(y_new)) * rtol
                e = (self.hE @ K) / scale
                err = math.sqrt(e @ e) / root_size
                if err < 1:
                    factor = _MAX_FACTOR if err == 0 else min(_MAX_FACTOR, _SAFETY * err ** _EXPONENT)
                    h_abs *= min(1.0, factor) if rejected else factor
                    break
                if not np.isfinite(err):
                    raise FloatingPointError(f"the finger's state is not finite at t = {t:.6g} s (the simulation diverged)")
                h_abs *= max(_MIN_FACTOR, _SAFETY * err ** _EXPONENT)
                rejected = True
            t, y = t_new, y_new
            K[0] = K[-1]    # first-same-as-last: the next step starts from f(y_new)
        self.tau, self.x = tau.copy(), y   # a copy: a law may hand back one array it keeps refilling
        return y


def simulate(ctrl, t_final, reference, mode="position", x0=None, sample_time=CONTROL_DELAY,
             delay_samples=1, link_locked=False, rtol=1e-6, atol=1e-9, law=None):
    """Simulate the finger under ``ctrl`` with a sample-and-hold controller and a control delay.

    Every ``sample_time`` the controller reads the state and computes the motor torques; they are
    applied ``delay_samples`` samples later and held until the next update. Between updates the
    nonlinear model is integrated with the RK45 steps :func:`scipy.integrate.solve_ivp` would take
    (its tableau, error norm and step-size control). With
    ``sample_time=None`` the controller acts continuously, without delay.

    Parameters
    ----------
    ctrl : FingerController
    t_final : float
        Duration [s].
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
    TimeResponse
        Unpacks as ``t, y``: the time points [s] and the tracked output, the joint positions ``q``
        [rad] (``mode="position"``) or the tendon forces [N] (``mode="force"``), one column each.
        ``x`` holds the states ``[theta, q, theta', q']`` as rows, ``u`` the applied motor torques
        [N m]; the named signals are ``theta`` (motor angles [rad]), ``q`` (joint angles [rad]),
        ``theta_dot`` and ``q_dot`` [rad/s], ``tau`` (the applied torques again, [N m]), ``force``
        (tendon forces [N]) and ``reference`` (the reference at each time point).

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
        refs = [np.atleast_1d(reference(t)) for t in ts]
    else:
        steps = int(round(t_final / sample_time))
        ts = np.arange(steps + 1) * sample_time
        xs = np.empty((steps + 1, x.size))
        taus = np.zeros((steps + 1, m))
        x = np.asarray(x, float)
        stepper = _HoldStepper(fg, link_locked, x, rtol, atol)
        pending = [np.array(law(x, reference(0.0)), dtype=float)] * delay_samples  # as if it had run before t = 0
        xs[0] = x
        refs = []      # the reference at each time point, as the controller was given it
        for k in range(steps):
            r_k = reference(ts[k])
            refs.append(np.atleast_1d(np.array(r_k, dtype=float)))
            pending.append(np.array(law(x, r_k), dtype=float))   # a copy: it waits delay_samples samples
            tau = pending.pop(0)
            taus[k] = tau
            x = stepper.hold(tau, x, ts[k], ts[k + 1])
            xs[k + 1] = x
        taus[-1] = taus[-2] if steps else taus[-1]
        refs.append(np.atleast_1d(np.array(reference(ts[-1]), dtype=float)))
    refs = np.array(refs)
    theta, q = xs[:, :m], xs[:, m:m + n]
    # TendonFinger.tendon_force for every row at once: stretch E theta - P q, then the tendon law
    force = fg.tendon.force(theta * fg.pulley - q @ fg.coupling.T)
    return TimeResponse(ts, q if mode == "position" else force, x=xs, u=taus,
                        signals={"theta": theta, "q": q, "theta_dot": xs[:, m + n:2 * m + n],
                                 "q_dot": xs[:, 2 * m + n:], "tau": taus, "force": force, "reference": refs})


def frequency_response(ctrl, omega, delay=0.0):
    """Gain and phase from ``q_des`` to ``q`` of the linearised loop at frequencies ``omega`` [rad/s].

    The reference enters through the impedance law (``q_des`` shifts the stiffness term); a pure
    control delay multiplies the controller's contribution by ``exp(-j omega delay)``.

    Parameters
    ----------
    ctrl : FingerController
    omega : array_like
        Frequencies [rad/s].
    delay : float, optional
        Control delay [s].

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
