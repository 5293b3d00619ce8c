"""The catalogue of scenes by name, with a default controller each, for the viewer and the command line."""
from __future__ import annotations

from .controllers import PD
from .dc_motor import DCMotorGearScene
from .direct_drive import DirectDriveScene
from .reach import LookAndReach
from .roger import RogerScene
from .tendon_finger import TendonFingerScene
from .two_link_arm import TwoLinkArmScene

__all__ = ["SCENES", "build", "default_controller"]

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
        return LookAndReach()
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
