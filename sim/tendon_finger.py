"""Scene: a one-joint finger turned by two antagonistic elastic tendons, each pulled by a motor.

Two motor rotors and the link are pymunk bodies on pivots, drawn by the viewer. Nothing but the
tendons couples them, and the light link rings at about 200 Hz, so the scene integrates the
three rotors itself, ten substeps per step, in plain floats: at every substep the positions move
with the rates (as pymunk would), the tendon forces follow from the stretches by the finger
model's force law (pretension included) and act as torques on the motors (``-r f``) and on the
joint (``P^T f``), with the motors' viscous and Coulomb friction and the joint's viscous friction.
(Through pymunk and numpy this cost about 140 us a step: ten round trips of numpy calls on
two-element arrays and ten ``space.step`` calls, for a few dozen multiplications.)
"""
from __future__ import annotations

import math

from course.models.tendon_finger import ExponentialTendon, default_finger

import pymunk

from .scene import Scene, Sensors

__all__ = ["TendonFingerScene", "FingerHold"]


class FingerHold:
    """The finger's demonstration controller: hold the pretension, PD on the joint through the difference.

    Each motor pulls its tendon's pretension; a PD law on the joint angle, damped on the motors'
    differential speed, adds and takes away half of its output from the two motors.

    Parameters
    ----------
    hold : float
        Motor torque that holds one tendon at its pretension, N m.
    goal : float, optional
        Joint angle to hold, rad.

    Attributes
    ----------
    reference : list of float
        NaN for the motors (no setpoint), ``goal`` for the joint.

    Examples
    --------
    >>> from sim.scene import Sensors
    >>> FingerHold(0.1)(0.0, Sensors(0.0, [0.0, 0.0, 0.5], [0.0, 0.0, 0.0]))
    [0.1, 0.1, 0.0]
    """

    def __init__(self, hold, goal=0.5):
        self.hold, self.goal = float(hold), float(goal)
        self.reference = [float("nan"), float("nan"), self.goal]

    def __call__(self, t, s):
        u = 0.5 * (self.goal - s.q[2]) - 0.06 * (s.qd[0] - s.qd[1]) / 2
        return [self.hold + u / 2, self.hold - u / 2, 0.0]


class TendonFingerScene(Scene):
    """The tendon-driven finger: DOFs ``motor_1``, ``motor_2`` (rad) and ``joint`` (rad).

    The command is one torque per DOF: the two motor torques (N m) and an external torque
    on the joint (a disturbance; zero normally). Readings add ``tendon_force`` (N, both
    tendons); the probes record the two tendon forces.

    Parameters
    ----------
    finger : course.models.tendon_finger.TendonFinger, optional
        The finger (the kit's default finger by default).
    pretension : float, optional
        Tendon force at rest, N: the motors start wound up to it.
    q0 : float, optional
        Initial joint angle, rad.
    substeps : int, optional
        Substeps per simulation step (the light link oscillates at a few hundred hertz).

    Attributes
    ----------
    state : list of float
        ``[theta_1, theta_2, q, omega_1, omega_2, omega_q]`` of the integrator (rad, rad/s); the
        pymunk bodies are set from it whenever they are drawn or :attr:`bodies` is read.

    Examples
    --------
    >>> scene = TendonFingerScene(pretension=20.0)
    >>> [round(f, 6) for f in scene.sense(0.0).tendon_force]
    [20.0, 20.0]
    """

    name = "tendon_finger"
    dof_names = ("motor_1", "motor_2", "joint")
    dof_units = ("rad", "rad", "rad")
    probe_names = ("tendon_force_1", "tendon_force_2")
    probe_units = ("N", "N")
    bounds = (-0.12, 0.12, -0.12, 0.12)

    def __init__(self, finger=None, pretension=20.0, q0=0.0, substeps=10):
        super().__init__()
        self.finger = finger or default_finger()
        if self.finger.m != 2 or self.finger.n != 1:
            raise ValueError(f"the scene draws a two-tendon, one-joint finger; got {self.finger.m} "
                             f"tendons and {self.finger.n} joints")
        self.substeps = substeps
        theta0 = self.finger.motor_positions_for_forces([pretension, pretension], [q0])
        static = self.space.static_body
        bodies = []
        for x, y, inertia, length, colour in ((-0.08, 0.04, self.finger.motor_inertia[0], 0.02, "darkorange"),
                                              (-0.08, -0.04, self.finger.motor_inertia[1], 0.02, "darkorange"),
                                              (0.0, 0.0, self.finger.link_inertia[0, 0], 0.08, "steelblue")):
            body = pymunk.Body(1.0, inertia)
            body.position = (x, y)
            mark = pymunk.Segment(body, (0, 0), (length, 0), 0.004)
            mark.sensor, mark.colour = True, colour
            self.space.add(body, mark, pymunk.PivotJoint(static, body, (x, y)))
            bodies.append(body)
        self._bodies = bodies
        self.state = [float(theta0[0]), float(theta0[1]), float(q0), 0.0, 0.0, 0.0]
        self.command = [0.0, 0.0, 0.0]
        self._law = self._force_law()
        fg = self.finger
        self._constants = tuple(float(v) for v in (
            *fg.pulley, *fg.coupling[:, 0], *fg.motor_inertia, fg.link_inertia[0, 0], *fg.motor_viscous,
            *fg.motor_coulomb, fg.coulomb_velocity, fg.link_viscous[0]))
        self.force = list(self._law(*self.state[:3]))
        self._sync()

    def _force_law(self):
        """``forces(theta_1, theta_2, q) -> (f_1, f_2)`` in plain floats (the model's law, unrolled)."""
        fg = self.finger
        (r1, r2), (p1, p2) = (float(v) for v in fg.pulley), (float(v) for v in fg.coupling[:, 0])
        law = fg.tendon
        if type(law) is ExponentialTendon:
            c, s_c = law.k0 * law.s_c, law.s_c
            expm1 = math.expm1

            def forces(t1, t2, q):
                return c * expm1((r1 * t1 - p1 * q) / s_c), c * expm1((r2 * t2 - p2 * q) / s_c)
        else:                                       # any other law: through the model, slower
            def forces(t1, t2, q):
                f = law.force([r1 * t1 - p1 * q, r2 * t2 - p2 * q])
                return float(f[0]), float(f[1])
        return forces

    @property
    def bodies(self):
        """The pymunk bodies of motor 1, motor 2 and the link, set to the current state."""
        self._sync()
        return self._bodies

    def _sync(self):
        for body, angle, rate in zip(self._bodies, self.state[:3], self.state[3:]):
            body.angle, body.angular_velocity = angle, rate

    def default_controller(self):
        """Return :class:`FingerHold` at this scene's pretension, holding the joint at 0.5 rad.

        Returns
        -------
        FingerHold

        Examples
        --------
        >>> TendonFingerScene().default_controller().reference[2]
        0.5
        """
        return FingerHold(self.finger.pulley[0] * float(self.force[0]))

    def read(self):
        t1, t2, q, w1, w2, wq = self.state
        lead = self.lead
        return [t1 + lead * w1, t2 + lead * w2, q + lead * wq], [w1, w2, wq]

    def sense(self, t):
        q, qd = self.read()
        return Sensors(t, q, qd, tendon_force=tuple(self.force))

    def probe(self):
        return (self.force[0], self.force[1])

    def actuate(self, torques, qd=None):
        self.command = [float(v) for v in torques]
        return list(self.command)

    def step(self, dt):
        if dt != self.dt:
            self.set_step(dt)
        n = self.substeps
        h = dt / n
        r1, r2, p1, p2, i1, i2, iq, d1, d2, c1, c2, v_c, dq = self._constants
        h1, h2, hq = h / i1, h / i2, h / iq
        forces, tanh = self._law, math.tanh
        tau1, tau2, tau_ext = self.command
        t1, t2, q, w1, w2, wq = self.state
        for _ in range(n):
            # pymunk's order: the positions move with the old rates, then the forces at the new
            # positions change the rates (symplectic: no energy creeps into the lightly damped link)
            t1 += h * w1
            t2 += h * w2
            q += h * wq
            f1, f2 = forces(t1, t2, q)
            a1 = tau1 - r1 * f1 - d1 * w1 - c1 * tanh(w1 / v_c)
            a2 = tau2 - r2 * f2 - d2 * w2 - c2 * tanh(w2 / v_c)
            aq = p1 * f1 + p2 * f2 + tau_ext - dq * wq
            w1 += h1 * a1
            w2 += h2 * a2
            wq += hq * aq
        self.state = [t1, t2, q, w1, w2, wq]
        lead = 0.5 * h            # the forces where read() reports the positions
        self.force = list(forces(t1 + lead * w1, t2 + lead * w2, q + lead * wq))
        self.time += dt

    def draw_items(self):
        self._sync()
        return super().draw_items()
