"""Scene: the 1-DOF direct-drive arm, a rotor of inertia J turning against a viscous damper B."""
from __future__ import annotations

import math

import pymunk

from .controllers import PD
from .scene import Scene

__all__ = ["DirectDriveScene"]


class DirectDriveScene(Scene):
    """A rotor pinned at the origin, driven by a torque, with viscous damping.

    Equation of motion: ``J thdd + B thd = tau``. The damper is integrated exactly over each
    step with the motor torque held (pymunk gets the constant torque that changes the rate as
    the damped rotor would), so with a torque held over the step the scene follows the
    zero-order-hold response of the model to within pymunk's rounding.

    Parameters
    ----------
    inertia : float
        Rotor inertia J in kg m^2.
    damping : float
        Viscous damping B in N m s/rad.
    max_torque : float, optional
        Motor torque limit in N m (none by default).
    angle : float, optional
        Initial angle in rad.
    length : float, optional
        Length of the drawn arm in m (drawing only).

    Examples
    --------
    >>> arm = DirectDriveScene(inertia=0.5, damping=1.0)
    >>> arm.actuate([1.0])
    [1.0]
    >>> arm.step(0.001); arm.read()[1][0] > 0
    True
    """

    name = "direct_drive"
    dof_names = ("theta",)
    dof_units = ("rad",)
    bounds = (-0.7, 0.7, -0.7, 0.7)

    def __init__(self, inertia=0.01, damping=0.1, max_torque=float("inf"), angle=0.0, length=0.5):
        super().__init__()
        self.inertia, self.damping, self.max_torque = inertia, damping, max_torque
        self.rotor = pymunk.Body(1.0, inertia)        # mass only matters to the pivot; rotation uses J
        self.rotor.angle = angle
        link = pymunk.Segment(self.rotor, (0, 0), (length, 0), 0.02)
        link.sensor = True                             # drawn, never collides
        link.colour = "steelblue"
        pivot = pymunk.PivotJoint(self.space.static_body, self.rotor, (0, 0))
        self.space.add(self.rotor, link, pivot)

        self.command = 0.0

    def default_controller(self):
        """Return a PD law to 1 rad with ``kp = 100 J`` and ``kd = 10 J`` (settles in about a second).

        Returns
        -------
        sim.controllers.PD

        Examples
        --------
        >>> DirectDriveScene(inertia=0.02).default_controller().kp
        [2.0]
        """
        return PD([self.inertia * 100.0], [self.inertia * 10.0], [1.0])

    def read(self):
        w = self.rotor.angular_velocity
        return [self.rotor.angle + self.lead * w], [w]

    def actuate(self, torques, qd=None):
        tau = min(self.max_torque, max(-self.max_torque, float(torques[0])))
        self.command = tau
        return [tau]

    def step(self, dt):
        if dt != self.dt:
            self.set_step(dt)
        n, rotor, J, B = self.substeps, self.rotor, self.inertia, self.damping
        h = dt / n
        decay = math.exp(-B * h / J)
        for _ in range(n):
            w = rotor.angular_velocity
            # the rate the damped rotor reaches under the held torque, and the torque that gets pymunk there
            w_next = w * decay + self.command / B * (1.0 - decay) if B > 0 else w + h * self.command / J
            rotor.torque = J * (w_next - w) / h
            self.space.step(h)
        self.time += dt
