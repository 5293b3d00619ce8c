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

    Parameters
    ----------
    t : float
        Time of the reading in s.
    q, qd : list of float
        Position (rad) and rate (rad/s) of every degree of freedom, in ``Scene.dof_names`` order.
    **extra
        Further readings a scene adds, stored as attributes of the same name.

    Attributes
    ----------
    t : float
        Time of the reading in s.
    q, qd : list of float
        Position (rad) and rate (rad/s) of every degree of freedom, in ``Scene.dof_names`` order.

    Scenes add their own readings as attributes (a motor current, a tendon force,
    Roger's eye images and hand contacts); each scene documents them.

    Examples
    --------
    >>> s = Sensors(0.25, [0.1], [0.0], current=1.5)
    >>> s.q, s.current
    ([0.1], 1.5)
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

    Returns
    -------
    None
        The torque is added to the bodies' accumulated ``torque`` for the next space step.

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
    The base constructor takes no parameters: it makes an empty space without gravity at time 0.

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

    Examples
    --------
    The cycle the runner goes through, by hand, on the direct-drive rotor:

    >>> from sim.direct_drive import DirectDriveScene
    >>> scene = DirectDriveScene(inertia=0.5, damping=1.0)
    >>> q, qd = scene.read()
    >>> scene.actuate([1.0], qd)
    [1.0]
    >>> scene.step(0.01)
    >>> round(scene.time, 3), scene.sense(scene.time).qd[0] > 0
    (0.01, True)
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
        """Return the positions and rates of every degree of freedom.

        Returns
        -------
        q, qd : list of float
            Positions (rad, or the unit in ``dof_units``) and rates, in ``dof_names`` order.

        Examples
        --------
        >>> from sim.direct_drive import DirectDriveScene
        >>> DirectDriveScene(angle=0.3).read()
        ([0.3], [0.0])
        """
        raise NotImplementedError

    def actuate(self, torques, qd=None):
        """Set the body torques for the next step from the commanded torques.

        Parameters
        ----------
        torques : sequence of float
            Commanded torque of every degree of freedom in N m (volts for a scene commanded
            in volts), in ``dof_names`` order.
        qd : list of float, optional
            The latest ``read()`` rate list (the runner passes it so that motor limits and
            dampers need no second read); None means read it now.

        Returns
        -------
        list of float
            The torques actually applied, after the scene's limits.

        Examples
        --------
        >>> from sim.direct_drive import DirectDriveScene
        >>> DirectDriveScene(max_torque=0.5).actuate([2.0])
        [0.5]
        """
        raise NotImplementedError

    def sense(self, t):
        """Take a sensor reading at time ``t`` (positions and rates unless a scene adds more).

        Parameters
        ----------
        t : float
            Time stamp of the reading in s.

        Returns
        -------
        Sensors
            The reading; scenes with extra sensors attach them as attributes.

        Examples
        --------
        >>> from sim.direct_drive import DirectDriveScene
        >>> DirectDriveScene(angle=0.2).sense(0.0)
        Sensors(t=0.0000, q=[0.2], qd=[0.0])
        """
        q, qd = self.read()
        return Sensors(t, q, qd)

    def probe(self):
        """Return the extra per-step quantities named in ``probe_names``.

        Returns
        -------
        tuple of float
            One value per name in ``probe_names`` (empty for the base class).

        Examples
        --------
        >>> from sim.direct_drive import DirectDriveScene
        >>> DirectDriveScene().probe()
        ()
        """
        return ()

    def step(self, dt):
        """Advance the physics by ``dt`` seconds, in ``substeps`` equal pymunk steps.

        Parameters
        ----------
        dt : float
            Step length in s.

        Returns
        -------
        None
            The space and ``time`` are advanced in place.

        Examples
        --------
        >>> from sim.direct_drive import DirectDriveScene
        >>> scene = DirectDriveScene()
        >>> scene.step(0.002); scene.step(0.002)
        >>> round(scene.time, 6)
        0.004
        """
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
        """Move the scene's target object to ``(x, y)`` (scenes without one ignore it).

        Parameters
        ----------
        x, y : float
            Target position in m, world frame.

        Returns
        -------
        None

        Examples
        --------
        >>> from sim.direct_drive import DirectDriveScene
        >>> DirectDriveScene().place_ball(0.1, 0.2) is None
        True
        """

    def draw_items(self):
        """List what a viewer draws, in metres.

        Returns
        -------
        list of tuple
            ``("circle", (x, y), r, colour)`` and ``("line", (x0, y0), (x1, y1), width, colour)``
            entries, one per circle or segment shape in the space.

        Examples
        --------
        >>> from sim.direct_drive import DirectDriveScene
        >>> [item[0] for item in DirectDriveScene().draw_items()]
        ['line']
        """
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
