"""Scene: a one-joint finger turned by two antagonistic elastic tendons, each pulled by a motor.

Two motor rotors and the link are pymunk bodies on pivots. At every substep the tendon
forces follow from the stretches by the finger model's force law (pretension included),
and act as torques on the motors (``-r f``) and on the joint (``P^T f``); friction on the
motors (viscous and Coulomb) and on the joint (viscous) comes from the same model.
"""
from __future__ import annotations

import numpy as np
import pymunk

from course.models.tendon_finger import default_finger

from .scene import Scene, Sensors, body_accessors

__all__ = ["TendonFingerScene"]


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
        for x, inertia, angle, length, colour in ((-0.08, self.finger.motor_inertia[0], theta0[0], 0.02, "darkorange"),
                                                  (-0.08, self.finger.motor_inertia[1], theta0[1], 0.02, "darkorange"),
                                                  (0.0, self.finger.link_inertia[0, 0], q0, 0.08, "steelblue")):
            y = {0: 0.04, 1: -0.04}.get(len(bodies), 0.0)
            body = pymunk.Body(1.0, inertia)
            body.angle, body.position = angle, (x, y)
            mark = pymunk.Segment(body, (0, 0), (length, 0), 0.004)
            mark.sensor, mark.colour = True, colour
            self.space.add(body, mark, pymunk.PivotJoint(static, body, (x, y)))
            bodies.append(body)
        self.bodies = bodies
        self._angles, self._rates, self._set = body_accessors(bodies)
        self.command = [0.0, 0.0, 0.0]
        self.force = [float(v) for v in self.finger.tendon_force(theta0, [q0])]

    def read(self):
        return self._angles(), self._rates()

    def sense(self, t):
        q, qd = self.read()
        return Sensors(t, q, qd, tendon_force=tuple(self.force))

    def probe(self):
        return (self.force[0], self.force[1])

    def actuate(self, torques, qd=None):
        self.command = [float(v) for v in torques]
        return list(self.command)

    def step(self, dt):
        finger, h = self.finger, dt / self.substeps
        r, P = finger.pulley, finger.coupling[:, 0]
        tau1, tau2, tau_ext = self.command
        for _ in range(self.substeps):
            (t1, t2, q), (w1, w2, wq) = self._angles(), self._rates()
            # pymunk moves the bodies with their old rates before it applies torques, so the
            # spring force is taken at the positions the bodies are about to reach: that
            # makes the scheme symplectic (no energy creeps into the lightly damped link).
            f = finger.tendon_force((t1 + h * w1, t2 + h * w2), (q + h * wq,))
            b = finger.motor_friction((w1, w2))
            self._set((tau1 - r[0] * f[0] + b[0],
                       tau2 - r[1] * f[1] + b[1],
                       float(P @ f) + tau_ext - finger.link_viscous[0] * wq))
            self.space.step(h)
        self.force = [float(v) for v in finger.tendon_force(self._angles()[:2], (self._angles()[2],))]
        self.time += dt
