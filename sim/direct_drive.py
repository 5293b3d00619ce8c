"""Scene: the 1-DOF direct-drive arm, a rotor of inertia J turning against a viscous damper B."""
from __future__ import annotations

import pymunk

from .scene import Scene

__all__ = ["DirectDriveScene"]


class DirectDriveScene(Scene):
    """A rotor pinned at the origin, driven by a torque, with viscous damping.

    Equation of motion: ``J thdd + B thd = tau`` (the damper torque ``-B thd`` is applied
    at every step from the current rate).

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

    def read(self):
        return [self.rotor.angle], [self.rotor.angular_velocity]

    def actuate(self, torques, qd=None):
        w = self.rotor.angular_velocity if qd is None else qd[0]
        tau = min(self.max_torque, max(-self.max_torque, float(torques[0])))
        self.rotor.torque = tau - self.damping * w
        return [tau]
