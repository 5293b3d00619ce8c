"""Scene: the direct-drive arm with a pendulum load and a disturbance torque, and a discrete PID to drive it.

The rotor of :mod:`sim.direct_drive` carries a bob; ``theta = 0`` hangs straight down. The load's
weight, the viscous damper and a disturbance torque are applied as torques at every pymunk sub-step,
so the scene obeys ``J theta'' + B theta' + mgl sin(theta) = u + tau_d`` with ``|u| <= max_torque``.
"""
from __future__ import annotations

import math

import pymunk

from course.models.pid import pid_step

from .scene import Scene

__all__ = ["PendulumArmScene", "PIDController", "step_at"]


class PendulumArmScene(Scene):
    """A rotor of inertia J with damping B and a pendulum load ``mgl``, driven by a limited torque.

    Parameters
    ----------
    inertia : float, optional
        Inertia J about the axis in kg m^2.
    damping : float, optional
        Viscous damping B in N m s/rad.
    mgl : float, optional
        Load weight times lever arm in N m.
    max_torque : float, optional
        Motor torque limit in N m (none by default).
    disturbance : float, optional
        Disturbance torque in N m (change :attr:`disturbance` during a run to switch it on).
    angle : float, optional
        Initial angle from hanging down in rad.
    length : float, optional
        Length of the drawn arm in m (drawing only).

    Attributes
    ----------
    disturbance : float
        The disturbance torque acting now, N m.

    Examples
    --------
    Held by exactly its holding torque the arm stays where it is:

    >>> arm = PendulumArmScene(inertia=0.05, damping=0.1, mgl=0.5, angle=math.pi / 2)
    >>> arm.actuate([0.5])
    [0.5]
    >>> for _ in range(100): arm.step(0.001)
    >>> round(arm.read()[0][0], 9) == round(math.pi / 2, 9)
    True
    """

    name = "pendulum_arm"
    dof_names = ("theta",)
    dof_units = ("rad",)
    bounds = (-0.7, 0.7, -0.7, 0.7)
    substeps = 2

    def __init__(self, inertia=0.05, damping=0.1, mgl=0.5, max_torque=float("inf"), disturbance=0.0,
                 angle=0.0, length=0.5):
        super().__init__()
        self.inertia, self.damping, self.mgl, self.max_torque = inertia, damping, mgl, max_torque
        self.disturbance = disturbance
        self.command = 0.0
        self.rotor = pymunk.Body(1.0, inertia)        # mass only matters to the pivot; rotation uses J
        self.rotor.angle = angle
        # the drawing points down at theta = 0: body x axis along -y of the world
        tip = (0.0, -length)
        link = pymunk.Segment(self.rotor, (0, 0), tip, 0.02)
        bob = pymunk.Circle(self.rotor, 0.06, tip)
        for shape, colour in ((link, "steelblue"), (bob, "darkorange")):
            shape.sensor = True                        # drawn, never collides
            shape.colour = colour
        pivot = pymunk.PivotJoint(self.space.static_body, self.rotor, (0, 0))
        self.space.add(self.rotor, link, bob, pivot)

    def default_controller(self):
        """Return a PID to 1 rad tuned by pole placement (three poles at -8 rad/s), with back-calculation.

        It runs every step of the runner's default 1 ms (``Ts = 1 ms``), as the viewer calls it.

        Returns
        -------
        PIDController

        Examples
        --------
        >>> PendulumArmScene().default_controller().reference
        [1.0]
        """
        from course.models.pid import PendulumArm, gains_for_poles

        arm = PendulumArm(self.inertia, self.damping, self.mgl)
        gains = gains_for_poles(arm, 1.0, [-8.0, -8.0, -8.0]).as_dict()
        return PIDController(dict(gains, Ts=1e-3, u_max=self.max_torque, Tt=0.1), 1.0, period=1e-3)

    def read(self):
        w = self.rotor.angular_velocity
        # a scene API that reports positions half a pymunk step ahead (``Scene.lead``) gets that; else the angle
        return [self.rotor.angle + getattr(self, "lead", 0.0) * w], [w]

    def actuate(self, torques, qd=None):
        tau = min(self.max_torque, max(-self.max_torque, float(torques[0])))
        self.command = tau
        return [tau]

    def step(self, dt):
        rotor, n = self.rotor, self.substeps
        h = dt / n
        for _ in range(n):
            # the load, the damper and the disturbance from this sub-step's state (semi-implicit Euler)
            rotor.torque = (self.command + self.disturbance - self.damping * rotor.angular_velocity
                            - self.mgl * math.sin(rotor.angle))
            self.space.step(h)
        self.time += dt


class PIDController:
    """Runs a PID step function as a simulator controller: ``controller(t, sensors) -> [u]``.

    Parameters
    ----------
    params : dict
        What ``step`` takes first (see :func:`course.models.pid.pid_step`).
    reference : float
        Setpoint in rad.
    period : float
        The control period in s, for the record only (the runner's ``control_period`` sets it).
    step : callable, optional
        ``step(params, state, r, y) -> (u, state)``; a student's function in lab 9.

    Attributes
    ----------
    reference : list of float
        ``[r]``, recorded by the runner.
    log : list of tuple
        ``(t, r, y, u)`` at every call.

    Examples
    --------
    >>> from sim import run
    >>> p = {"Kp": 2.0, "Ki": 1.0, "Kd": 0.2, "Tf": 0.0, "Ts": 0.01, "u_max": 1.0, "Tt": 0.1}
    >>> rec = run(PendulumArmScene(), PIDController(p, 0.5, 0.01), 0.05, control_period=10)
    >>> len(rec), rec.reference[0].tolist()
    (50, [0.5])
    """

    def __init__(self, params, reference, period, step=pid_step):
        self.params, self.step, self.period = dict(params), step, period
        self.reference = [float(reference)]
        self.state = None
        self.log = []

    def __call__(self, t, sensors):
        r, y = self.reference[0], float(sensors.q[0])
        u, self.state = self.step(self.params, self.state, r, y)
        self.log.append((t, r, y, u))
        return [u]


def step_at(seconds, dt, name, **changes):
    """Return ``{step: f}`` for :func:`sim.run`'s ``events``: at ``seconds`` set scene attributes.

    Parameters
    ----------
    seconds : float
        When, in s.
    dt : float
        The runner's step in s.
    name : str
        Event name shown in the recorder.
    **changes
        Attribute names and values, e.g. ``disturbance=0.2``.

    Returns
    -------
    dict of int to callable

    Examples
    --------
    >>> scene = PendulumArmScene()
    >>> ev = step_at(0.5, 0.001, "load", disturbance=0.3)
    >>> list(ev), ev[500](scene), scene.disturbance
    ([500], None, 0.3)
    """
    def event(scene):
        for key, value in changes.items():
            setattr(scene, key, value)

    event.__name__ = name
    return {int(round(seconds / dt)): event}
