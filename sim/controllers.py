"""Ready-made controllers: independent-joint PD, and PD through the computed-torque compensator."""
from __future__ import annotations

import math

from course.models.two_link_arm import computed_torque, wrap_angle

__all__ = ["PD", "ComputedTorquePD"]

_PI, _TWO_PI = math.pi, 2 * math.pi


class PD:
    """Independent-joint PD law ``tau = kp (ref - q) - kd qd`` on every DOF.

    Parameters
    ----------
    kp, kd : sequence of float
        Gains per DOF (N m/rad and N m s/rad).
    reference : sequence of float
        Setpoint per DOF in rad; may be changed between runs or by an event.
    wrap : bool, optional
        Wrap the position error to [-pi, pi) (for joints that turn freely).

    Examples
    --------
    >>> pd = PD([2.0], [0.5], [1.0])
    >>> from sim.scene import Sensors
    >>> pd(0.0, Sensors(0.0, [0.25], [1.0]))
    [1.0]
    """

    def __init__(self, kp, kd, reference, wrap=False):
        # plain floats: numpy scalars would make every multiplication a numpy call
        self.kp, self.kd = [float(v) for v in kp], [float(v) for v in kd]
        self.reference = [float(v) for v in reference]
        self.wrap = wrap
        if not len(self.kp) == len(self.kd) == len(self.reference):
            raise ValueError(f"kp, kd and reference need one entry per DOF; got lengths "
                             f"{len(self.kp)}, {len(self.kd)}, {len(self.reference)}")

    def __call__(self, t, sensors):
        q, qd, ref = sensors.q, sensors.qd, self.reference
        if self.wrap:
            return [kp * ((r - x + _PI) % _TWO_PI - _PI) - kd * v
                    for kp, kd, r, x, v in zip(self.kp, self.kd, ref, q, qd)]
        return [kp * (r - x) - kd * v for kp, kd, r, x, v in zip(self.kp, self.kd, ref, q, qd)]


class ComputedTorquePD:
    """PD in joint acceleration passed through the arm's computed-torque compensator.

    ``tau = M(q) (kp e - kd qd) + V(q, qd)`` so each joint of the arm follows
    ``qdd + kd qd + kp q = kp ref``.

    Parameters
    ----------
    arm : course.models.two_link_arm.TwoLinkArm
        The model used by the compensator.
    kp, kd : sequence of float, length 2
        Gains per joint in 1/s^2 and 1/s.
    reference : sequence of float, length 2
        Joint setpoints in rad.
    joints : tuple of int, optional
        Which entries of the scene's ``q`` are the shoulder and elbow (others get zero torque).
    n_dof : int, optional
        Length of the torque list returned.

    Examples
    --------
    >>> from course.models.roger import ARM
    >>> from sim import run
    >>> from sim.two_link_arm import TwoLinkArmScene
    >>> scene = TwoLinkArmScene()
    >>> rec = run(scene, ComputedTorquePD(scene.model, (36.0, 36.0), (12.0, 12.0), (0.5, -0.5)), 3.0)
    >>> [round(float(v), 3) for v in rec.actual[-1]]
    [0.5, -0.5]
    """

    def __init__(self, arm, kp, kd, reference, joints=(0, 1), n_dof=2):
        self.arm, self.kp, self.kd = arm, list(kp), list(kd)
        self.joints, self.n_dof = tuple(joints), n_dof
        self.reference = [float("nan")] * n_dof
        for j, r in zip(self.joints, reference):
            self.reference[j] = r

    def __call__(self, t, sensors):
        i, j = self.joints
        q = (sensors.q[i], sensors.q[j])
        qd = (sensors.qd[i], sensors.qd[j])
        acc = [kp * wrap_angle(self.reference[n] - x) - kd * v
               for kp, kd, n, x, v in zip(self.kp, self.kd, self.joints, q, qd)]
        tau = computed_torque(self.arm, q, qd, acc)
        out = [0.0] * self.n_dof
        out[i], out[j] = float(tau[0]), float(tau[1])
        return out
