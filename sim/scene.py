"""The scene interface shared by every model: named degrees of freedom, sensing, actuation, stepping."""
from __future__ import annotations

import pymunk
from pymunk._chipmunk import lib as _cp

__all__ = ["Scene", "Sensors", "joint_torque", "body_accessors"]


def body_accessors(bodies):
    """Return fast ``(angles, rates, set_torques)`` functions for a list of pymunk bodies.

    They call Chipmunk directly instead of going through pymunk's property wrappers,
    which costs about a tenth (the runner reads and drives every body at every step).

    Parameters
    ----------
    bodies : sequence of pymunk.Body
        Bodies, in the order the functions use.

    Returns
    -------
    tuple of callable
        ``angles() -> list``, ``rates() -> list``, ``set_torques(list)``.

    Examples
    --------
    >>> b = pymunk.Body(1.0, 1.0); b.angle = 0.5
    >>> angles, rates, set_torques = body_accessors([b])
    >>> angles(), rates()
    ([0.5], [0.0])
    >>> set_torques([2.0]); b.torque
    2.0
    """
    ptrs = [b._body for b in bodies]      # keep the bodies alive through the list below
    get_a, get_w, set_t = _cp.cpBodyGetAngle, _cp.cpBodyGetAngularVelocity, _cp.cpBodySetTorque
    keep = list(bodies)

    def angles():
        return [get_a(p) for p in ptrs]

    def rates():
        return [get_w(p) for p in ptrs]

    def set_torques(values):
        for p, v in zip(ptrs, values):
            set_t(p, v)

    angles.bodies = rates.bodies = set_torques.bodies = keep
    return angles, rates, set_torques


class Sensors:
    """One reading of a scene, taken at the start of a control period.

    Attributes
    ----------
    t : float
        Time of the reading in s.
    q, qd : list of float
        Position (rad) and rate (rad/s) of every degree of freedom, in ``Scene.dof_names`` order.

    Scenes add their own readings as attributes (a motor current, a tendon force,
    Roger's eye images and hand contacts); each scene documents them.
    """

    __slots__ = ("t", "q", "qd", "__dict__")

    def __init__(self, t, q, qd, **extra):
        self.t = t
        self.q = q
        self.qd = qd
        self.__dict__.update(extra)

    def __repr__(self):
        extra = ", ".join(f"{k}={v!r}" for k, v in self.__dict__.items())
        return f"Sensors(t={self.t:.4f}, q={self.q}, qd={self.qd}{', ' if extra else ''}{extra})"


def joint_torque(parent, child, tau):
    """Apply a joint torque ``tau`` between two pymunk bodies (child positive, parent reaction).

    Parameters
    ----------
    parent, child : pymunk.Body
        The bodies the joint connects; a static parent takes no torque.
    tau : float
        Torque in N m, counter-clockwise positive on the child.

    Examples
    --------
    >>> space = pymunk.Space()
    >>> link = pymunk.Body(1.0, 1.0)
    >>> joint_torque(space.static_body, link, 2.5)
    >>> link.torque
    2.5
    """
    child.torque = child.torque + tau
    if parent.body_type == pymunk.Body.DYNAMIC:
        parent.torque = parent.torque - tau


class Scene:
    """Base class of the simulator's scenes.

    A subclass builds its pymunk space in ``__init__`` and implements :meth:`read`,
    :meth:`actuate` and, when it has more than positions and rates to report,
    :meth:`sense`. The runner (:func:`sim.run`) calls, every step,
    ``read()``, ``actuate(torques, qd)`` and then ``step(dt)``; every control period ``sense(t)``.

    Attributes
    ----------
    name : str
        Short name used by ``course sim NAME``.
    dof_names : tuple of str
        The degrees of freedom, in the order of ``q``, ``qd`` and torque lists.
    dof_units : tuple of str
        Unit of each degree of freedom (``"rad"`` for joints).
    probe_names : tuple of str
        Extra per-step quantities the recorder keeps (see :meth:`probe`).
    probe_units : tuple of str
        Their units.
    bounds : tuple of float
        ``(xmin, xmax, ymin, ymax)`` of the drawing, in m.
    substeps : int
        pymunk steps per simulation step (each of ``dt / substeps``).
    """

    name = "scene"
    dof_names = ()
    dof_units = ()
    probe_names = ()
    probe_units = ()
    bounds = (-1.0, 1.0, -1.0, 1.0)
    substeps = 1

    def __init__(self):
        self.space = pymunk.Space()
        self.space.gravity = (0.0, 0.0)
        self.time = 0.0

    # -- interface used by the runner -------------------------------------------------
    def read(self):
        """Return ``(q, qd)``: lists of positions and rates of every DOF."""
        raise NotImplementedError

    def actuate(self, torques, qd=None):
        """Set the body torques for the next step from commanded ``torques``; return those applied.

        ``qd`` is the latest ``read()`` rate list (the runner passes it so that motor
        limits and dampers need no second read); None means read it now.
        """
        raise NotImplementedError

    def sense(self, t):
        """Return a :class:`Sensors` reading at time ``t`` (positions and rates by default)."""
        q, qd = self.read()
        return Sensors(t, q, qd)

    def probe(self):
        """Return a tuple of the extra quantities named in ``probe_names``."""
        return ()

    def step(self, dt):
        """Advance the physics by ``dt`` seconds."""
        n = self.substeps
        if n == 1:
            self.space.step(dt)
        else:
            h = dt / n
            for _ in range(n):
                self.space.step(h)
        self.time += dt

    # -- optional -----------------------------------------------------------------------
    def place_ball(self, x, y):
        """Move the scene's target object to ``(x, y)`` (scenes without one ignore it)."""

    def draw_items(self):
        """Return what a viewer draws: a list of ``("circle", (x, y), r, colour)`` and
        ``("line", (x0, y0), (x1, y1), width, colour)`` tuples in metres."""
        items = []
        for shape in self.space.shapes:
            body = shape.body
            if isinstance(shape, pymunk.Circle):
                centre = body.local_to_world(shape.offset)
                items.append(("circle", tuple(centre), shape.radius, getattr(shape, "colour", "grey")))
            elif isinstance(shape, pymunk.Segment):
                a, b = body.local_to_world(shape.a), body.local_to_world(shape.b)
                items.append(("line", tuple(a), tuple(b), max(shape.radius * 2, 0.01),
                              getattr(shape, "colour", "black")))
        return items
