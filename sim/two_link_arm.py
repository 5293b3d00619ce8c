"""Scene: a planar two-link arm with point masses at the link ends, torque driven at both joints."""
from __future__ import annotations

import math
from dataclasses import replace

import pymunk

from course.models.two_link_arm import TwoLinkArm

from .controllers import PD
from .scene import Scene

__all__ = ["TwoLinkArmScene", "add_two_link_arm", "MIN_MOMENT"]

#: pymunk needs a positive moment per body; the point masses get this tiny one (kg m^2).
MIN_MOMENT = 1e-6


def add_two_link_arm(space, arm, shoulder, q, colour="steelblue", hand_radius=None, decor=None):
    """Add the two bodies and pivots of an arm to ``space``; return ``(link1, link2, hand_shape)``.

    Each link is a body whose origin is its joint and whose centre of gravity is the
    point mass at its far end, so pymunk integrates exactly the point-mass model.

    Parameters
    ----------
    space : pymunk.Space
        Space to add to.
    arm : course.models.two_link_arm.TwoLinkArm
        Lengths, masses and (tiny) inertias.
    shoulder : tuple of float
        Shoulder position in the world, m.
    q : tuple of float
        Initial (shoulder, elbow) angles, rad.
    colour : str, optional
        Drawing colour.
    hand_radius : float, optional
        Radius of a circle shape at the hand (for touch); none by default.
    decor : list, optional
        If given, the links' drawn segments go into this list instead of the space
        (see :attr:`sim.scene.Scene.decor`).

    Returns
    -------
    tuple
        ``(link1, link2, hand)``: the two bodies and the hand shape (None without ``hand_radius``).

    Examples
    --------
    >>> import pymunk
    >>> from course.models.roger import ARM
    >>> space = pymunk.Space()
    >>> link1, link2, hand = add_two_link_arm(space, ARM, (0.0, 0.18), (math.pi / 2, 0.0))
    >>> [round(c, 6) + 0.0 for c in link2.local_to_world((ARM.l2, 0.0))]
    [0.0, 1.18]
    """
    x0, y0 = shoulder
    link1 = pymunk.Body(arm.m1, max(arm.i1, MIN_MOMENT))
    link1.center_of_gravity = (arm.l1, 0.0)
    link1.angle = q[0]                  # angle first: pymunk turns a body about its centre of gravity
    link1.position = (x0, y0)
    elbow = link1.local_to_world((arm.l1, 0.0))
    link2 = pymunk.Body(arm.m2, max(arm.i2, MIN_MOMENT))
    link2.center_of_gravity = (arm.l2, 0.0)
    link2.angle = q[0] + q[1]
    link2.position = elbow
    shapes = [pymunk.Segment(link1, (0, 0), (arm.l1, 0), 0.015),
              pymunk.Segment(link2, (0, 0), (arm.l2, 0), 0.015)]
    for s in shapes:
        s.sensor = True                      # links are drawn but never collide
        s.colour = colour
    if decor is not None:
        decor.extend(shapes)
        shapes = []
    hand = None
    if hand_radius:
        hand = pymunk.Circle(link2, hand_radius, (arm.l2, 0.0))
        hand.colour = colour
        shapes.append(hand)
    space.add(link1, link2, *shapes,
              pymunk.PivotJoint(space.static_body, link1, (x0, y0)),
              pymunk.PivotJoint(link1, link2, elbow))
    return link1, link2, hand


class TwoLinkArmScene(Scene):
    """A two-link arm with its shoulder at the origin, no gravity (seen from above).

    Parameters
    ----------
    arm : course.models.two_link_arm.TwoLinkArm, optional
        Arm parameters (Roger's arm by default); zero inertias are raised to ``MIN_MOMENT``.
    q0 : tuple of float, optional
        Initial joint angles, rad.
    max_torque : tuple of float, optional
        Torque limit per joint, N m (none by default).

    Attributes
    ----------
    model : TwoLinkArm
        The parameters pymunk actually integrates (with the inertia floor), for comparisons.

    Examples
    --------
    >>> scene = TwoLinkArmScene()
    >>> [round(v, 6) for v in scene.read()[0]]
    [0.0, 0.0]
    """

    name = "two_link_arm"
    dof_names = ("shoulder", "elbow")
    dof_units = ("rad", "rad")
    bounds = (-1.2, 1.2, -1.2, 1.2)

    def __init__(self, arm=None, q0=(0.0, 0.0), max_torque=(math.inf, math.inf)):
        super().__init__()
        from course.models.roger import ARM
        arm = arm or ARM
        self.model = replace(arm, i1=max(arm.i1, MIN_MOMENT), i2=max(arm.i2, MIN_MOMENT))
        self.max_torque = tuple(max_torque)
        self.link1, self.link2, _ = add_two_link_arm(self.space, self.model, (0.0, 0.0), q0)

    def default_controller(self):
        """Return a PD law that swings the arm to (1.0, -1.2) rad, errors wrapped.

        Returns
        -------
        sim.controllers.PD

        Examples
        --------
        >>> TwoLinkArmScene().default_controller().reference
        [1.0, -1.2]
        """
        return PD([4.0, 2.0], [0.8, 0.3], [1.0, -1.2], wrap=True)

    def read(self):
        a1, a2 = self.link1.angle, self.link2.angle
        w1, w2 = self.link1.angular_velocity, self.link2.angular_velocity
        lead = self.lead
        return [a1 + lead * w1, a2 - a1 + lead * (w2 - w1)], [w1, w2 - w1]

    def actuate(self, torques, qd=None):
        m1, m2 = self.max_torque
        t1 = min(m1, max(-m1, float(torques[0])))
        t2 = min(m2, max(-m2, float(torques[1])))
        self.link1.torque = t1 - t2          # the elbow motor reacts on link 1
        self.link2.torque = t2
        return [t1, t2]
