"""The scene interface shared by every model: named degrees of freedom, sensing, actuation, stepping."""
from __future__ import annotations

import pymunk

__all__ = ["Scene", "Sensors", "REGISTRY", "DEFAULT_DT"]

#: Step length a scene assumes until the runner tells it otherwise (:meth:`Scene.set_step`), s.
DEFAULT_DT = 1e-3

#: Every scene class with a name, by that name: a subclass registers itself when it is defined.
REGISTRY = {}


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


class Scene:
    """Base class of the simulator's scenes.

    A subclass builds its pymunk space in ``__init__`` and implements :meth:`read`,
    :meth:`actuate` and, when it has more than positions and rates to report,
    :meth:`sense`. The runner (:func:`sim.run`) calls, every step,
    ``read()``, ``actuate(torques, qd)`` and then ``step(dt)``; every control period ``sense(t)``.
    The base constructor takes no parameters: it makes an empty space without gravity at time 0.

    A scene describes itself: a subclass that sets ``name`` is registered under it when the
    class is defined (``course sim NAME`` and :func:`sim.scenes.build` find it there), its
    :meth:`default_controller` is what the viewer and the command line run, and a scene with
    something to click on (Roger's ball) names it in ``target`` and moves it in
    :meth:`place_target`.

    Timing: pymunk moves the bodies with the rates of the previous step and then changes the
    rates by this step's torques. A scene therefore reports each position half a pymunk step
    ahead of the bodies (``q = angle + h/2 rate``, :attr:`lead`): with that reading the torque a
    controller computes from reading ``k`` acts during step ``k``, and a torque held over a step
    moves ``q`` by exactly ``h qd + h^2 a / 2`` (the zero-order hold of a real motor driver).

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
    target : str or None
        What :meth:`place_target` moves (``"ball"``), or None for a scene without a target.
    default_target : tuple of float or None
        Where the command line puts the target when none is given, m.
    lead : float
        Half a pymunk step, s: how far ahead of the bodies positions are reported.
    dt : float or None
        The step length the runner announced (:meth:`set_step`); None before that.
    decor : list of pymunk.Shape
        Shapes that are only drawn: attached to bodies but kept out of the space, so that
        Chipmunk does not index them at every step.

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
    target = None
    default_target = None

    def __init_subclass__(cls, **kwargs):
        super().__init_subclass__(**kwargs)
        if "name" in cls.__dict__:
            REGISTRY[cls.name] = cls

    def __init__(self):
        self.space = pymunk.Space()
        self.space.gravity = (0.0, 0.0)
        self.time = 0.0
        self.dt = None
        self.decor = []

    @property
    def lead(self):
        """Half a pymunk step in s (``dt / substeps / 2``; 1 ms steps until :meth:`set_step` says otherwise)."""
        return 0.5 * (self.dt or DEFAULT_DT) / self.substeps

    def set_step(self, dt):
        """Tell the scene the step length the runner will use (it sets :attr:`lead`).

        The runner calls it before the first step; :meth:`step` calls it when ``dt`` changes.

        Parameters
        ----------
        dt : float
            Step length in s.

        Returns
        -------
        None

        Examples
        --------
        >>> from sim.direct_drive import DirectDriveScene
        >>> scene = DirectDriveScene(); scene.set_step(2e-3); scene.lead
        0.001
        """
        self.dt = dt

    def default_controller(self):
        """Return a controller that shows the scene doing something sensible.

        Returns
        -------
        callable
            ``controller(t, sensors) -> torques``.

        Raises
        ------
        NotImplementedError
            For a scene that does not define one.

        Examples
        --------
        >>> from sim.direct_drive import DirectDriveScene
        >>> DirectDriveScene().default_controller().reference
        [1.0]
        """
        raise NotImplementedError(f"scene {self.name!r} has no default controller")

    def place_target(self, x, y):
        """Move the scene's target (``target`` names it) to ``(x, y)``.

        Parameters
        ----------
        x, y : float
            Target position in m, world frame.

        Returns
        -------
        None

        Raises
        ------
        ValueError
            Where the target cannot go (outside the world, inside the robot), or for a scene
            without a target.

        Examples
        --------
        >>> from sim.direct_drive import DirectDriveScene
        >>> DirectDriveScene().place_target(0.1, 0.2)
        Traceback (most recent call last):
        ...
        ValueError: scene 'direct_drive' has nothing to place
        """
        raise ValueError(f"scene {self.name!r} has nothing to place")

    def target_problem(self, x, y):
        """Say why the target would not be useful at ``(x, y)``, or return None.

        :meth:`place_target` refuses positions where the target cannot be; this is the softer
        question a viewer asks after a click (Roger: can it see the ball there, can an arm reach it).

        Parameters
        ----------
        x, y : float
            Position in m, world frame.

        Returns
        -------
        str or None
            A sentence for the user, or None when nothing stands in the way.

        Examples
        --------
        >>> from sim.direct_drive import DirectDriveScene
        >>> DirectDriveScene().target_problem(0.0, 0.0) is None
        True
        """
        return None

    # -- interface used by the runner -------------------------------------------------
    def read(self):
        """Return the positions and rates of every degree of freedom.

        Returns
        -------
        q, qd : list of float
            Positions (rad, or the unit in ``dof_units``) and rates, in ``dof_names`` order;
            positions are reported :attr:`lead` ahead of the bodies (see the class notes).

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
        if dt != self.dt:
            self.set_step(dt)
        n = self.substeps
        if n == 1:
            self.space.step(dt)
        else:
            h = dt / n
            for _ in range(n):
                self.space.step(h)
        self.time += dt

    def cycle(self, torques, qd, dt):
        """Actuate, probe and step in one call: what the runner does at every step.

        A scene may replace it by one function doing the three at once (Roger does: at 1 kHz
        the calls themselves cost as much as the physics).

        Parameters
        ----------
        torques : sequence of float
            As for :meth:`actuate`.
        qd : list of float
            The latest rates, as for :meth:`actuate`.
        dt : float
            Step length in s.

        Returns
        -------
        applied : list of float
            The torques applied (:meth:`actuate`).
        probes : tuple of float
            :meth:`probe` taken before the step.

        Examples
        --------
        >>> from sim.direct_drive import DirectDriveScene
        >>> scene = DirectDriveScene(max_torque=0.5)
        >>> scene.cycle([2.0], [0.0], 0.001), round(scene.time, 6)
        (([0.5], ()), 0.001)
        """
        applied = self.actuate(torques, qd)
        probes = self.probe()
        self.step(dt)
        return applied, probes

    # -- drawing ------------------------------------------------------------------------
    def draw_items(self):
        """List what a viewer draws, in metres.

        Returns
        -------
        list of tuple
            ``("circle", (x, y), r, colour)`` and ``("line", (x0, y0), (x1, y1), width, colour)``
            entries, one per circle or segment shape in the space or in :attr:`decor`.

        Examples
        --------
        >>> from sim.direct_drive import DirectDriveScene
        >>> [item[0] for item in DirectDriveScene().draw_items()]
        ['line']
        """
        items = []
        for shape in self.decor + list(self.space.shapes):      # the decor underneath
            body = shape.body
            if isinstance(shape, pymunk.Circle):
                centre = body.local_to_world(shape.offset)
                items.append(("circle", tuple(centre), shape.radius, getattr(shape, "colour", "grey")))
            elif isinstance(shape, pymunk.Segment):
                a, b = body.local_to_world(shape.a), body.local_to_world(shape.b)
                items.append(("line", tuple(a), tuple(b), max(shape.radius * 2, 0.01),
                              getattr(shape, "colour", "black")))
        return items
