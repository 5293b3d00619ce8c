"""The catalogue of scenes by name, with a default controller each, for the viewer and the command line."""
from __future__ import annotations

import math

from course.models import roger as R

from .controllers import PD
from .dc_motor import DCMotorGearScene
from .direct_drive import DirectDriveScene
from .roger import RogerScene
from .tendon_finger import TendonFingerScene
from .two_link_arm import TwoLinkArmScene

__all__ = ["SCENES", "build", "default_controller", "RogerReach"]

#: Scene classes by the name ``course sim NAME`` takes.
SCENES = {
    "direct_drive": DirectDriveScene,
    "dc_motor": DCMotorGearScene,
    "tendon_finger": TendonFingerScene,
    "two_link_arm": TwoLinkArmScene,
    "roger": RogerScene,
}


def build(name, **kwargs):
    """Build a fresh scene by name.

    Parameters
    ----------
    name : str
        One of :data:`SCENES`.
    **kwargs
        Passed to the scene's constructor.

    Returns
    -------
    sim.scene.Scene

    Examples
    --------
    >>> build("direct_drive").dof_names
    ('theta',)
    """
    if name not in SCENES:
        raise KeyError(f"no scene named {name!r}; the scenes are {', '.join(SCENES)}")
    return SCENES[name](**kwargs)


class RogerReach:
    """Demonstration controller for Roger: foveate both eyes on the ball, then reach for it.

    The eyes run a PD law toward ``eye angle + angular error in the image``; once both
    have settled on the ball its position is triangulated, the nearer arm is sent to it
    by inverse kinematics and PD, the other arm holds its pose. Everything it uses comes
    from :mod:`course.models.roger` (the lab asks students to write these pieces).

    Parameters
    ----------
    eye_gains, arm_gains : tuple of float
        ``(kp, kd)`` for the eyes and for the arm joints.
    """

    def __init__(self, eye_gains=(0.08, 0.004), arm_gains=(40.0, 4.0)):
        self.eye_gains, self.arm_gains = eye_gains, arm_gains
        self.reference = list(R.HOME)
        self.target = None

    def __call__(self, t, s):
        errors = [R.image_angle_error(img) for img in s.images]
        for k in (0, 1):
            if errors[k] is not None:
                self.reference[k] = max(-R.EYE_LIMIT, min(R.EYE_LIMIT, s.q[k] + errors[k]))
        settled = all(e is not None and abs(e) < 0.01 for e in errors) and abs(s.qd[0]) + abs(s.qd[1]) < 0.2
        if settled and self.target is None:
            x, y = R.triangulate(s.q[0], s.q[1])
            side = R.choose_arm(x, y)
            try:
                angles = R.reach_angles(x, y, side)
            except ValueError:           # out of reach: keep looking
                angles = None
            if angles is not None:
                self.target = (x, y)
                i = 2 if side == "left" else 4
                self.reference[i:i + 2] = [float(a) for a in angles]
        kp_e, kd_e = self.eye_gains
        kp_a, kd_a = self.arm_gains
        tau = [kp_e * (self.reference[k] - s.q[k]) - kd_e * s.qd[k] for k in (0, 1)]
        for j in range(2, 6):
            err = (self.reference[j] - s.q[j] + math.pi) % (2 * math.pi) - math.pi
            tau.append(kp_a * err - kd_a * s.qd[j])
        return tau

    def forget(self):
        """Start over (after the ball moved)."""
        self.target = None


def default_controller(scene):
    """Return a controller that shows the scene doing something sensible.

    Parameters
    ----------
    scene : sim.scene.Scene
        A scene from :data:`SCENES`.

    Returns
    -------
    callable
        ``controller(t, sensors) -> torques``.

    Examples
    --------
    >>> from sim import run
    >>> rec = run(build("two_link_arm"), default_controller(build("two_link_arm")), 0.01)
    >>> rec.reference[0].round(2)
    array([ 1. , -1.2])
    """
    if isinstance(scene, RogerScene):
        return RogerReach()
    if isinstance(scene, DirectDriveScene):
        return PD([scene.inertia * 100.0], [scene.inertia * 10.0], [1.0])
    if isinstance(scene, DCMotorGearScene):
        return PD([200.0], [5.0], [1.0])            # volts per radian of load error
    if isinstance(scene, TendonFingerScene):
        hold = scene.finger.pulley[0] * float(scene.force[0])

        class Finger:
            reference = [float("nan"), float("nan"), 0.5]

            def __call__(self, t, s):
                # PD on the joint angle, damped on the motors' differential speed
                u = 0.5 * (0.5 - s.q[2]) - 0.06 * (s.qd[0] - s.qd[1]) / 2
                return [hold + u / 2, hold - u / 2, 0.0]
        return Finger()
    if isinstance(scene, TwoLinkArmScene):
        return PD([4.0, 2.0], [0.8, 0.3], [1.0, -1.2], wrap=True)
    raise TypeError(f"no default controller for {type(scene).__name__}")
