"""Scene: Roger-the-Crab, two two-link arms and two pan-only eyes around a fixed body, and a ball."""
from __future__ import annotations

import math
from dataclasses import replace

import pymunk

from course.models import roger as R

from .chipmunk import ContactWatch, state_reader, step_function, torque_writer
from .scene import Scene, Sensors
from .two_link_arm import add_two_link_arm, MIN_MOMENT

__all__ = ["RogerScene", "RogerSensors"]

_LEFT_HAND, _RIGHT_HAND, _BALL = 1, 2, 3
_PARKED = (50.0, 50.0)       # where the ball waits when none is placed (far outside the world)


class RogerSensors(Sensors):
    """Roger's readings.

    Parameters
    ----------
    t : float
        Time of the reading, s.
    q, qd : list of float
        Joint angles (rad) and rates (rad/s) in ``course.models.roger.DOF_NAMES`` order.
    contact : tuple of bool
        ``(left, right)``: the hand touches the ball.
    contact_force : tuple of float
        ``(left, right)`` contact force magnitude on each hand, N.
    ball : tuple of float or None
        Ball position (m) the eye images are rendered from; None when there is no ball.

    Attributes
    ----------
    t, q, qd
        Time (s), joint angles (rad) and rates (rad/s) in ``course.models.roger.DOF_NAMES`` order.
    images : tuple of numpy.ndarray
        ``(left, right)`` eye images, 128 labels each (0 background, 1 ball, 2 hand);
        rendered on first access from the state of this reading.
    contact : tuple of bool
        ``(left, right)``: the hand touches the ball.
    contact_force : tuple of float
        ``(left, right)`` contact force magnitude on each hand, N.

    Examples
    --------
    >>> s = RogerSensors(0.0, list(R.HOME), [0.0] * 6, (False, False), (0.0, 0.0), None)
    >>> [int(image.max()) <= 2 for image in s.images], s.contact
    ([True, True], (False, False))
    """

    __slots__ = ("contact", "contact_force", "_ball", "_images")

    def __init__(self, t, q, qd, contact, contact_force, ball):
        # written out (no **kwargs): one of these is made every control period
        self.t, self.q, self.qd = t, q, qd
        self.contact, self.contact_force, self._ball, self._images = contact, contact_force, ball, None

    @property
    def images(self):
        cache = self._images
        if cache is None:
            q, ball = self.q, self._ball
            hands = R.hand_positions(q)
            circles = [(R.HAND, hands[0], R.R_TACTILE), (R.HAND, hands[1], R.R_TACTILE)]
            if ball is not None:
                circles.append((R.BALL, ball, R.R_BALL))
            cache = (R.eye_image(R.eye_position("left"), q[0], circles),
                     R.eye_image(R.eye_position("right"), q[1], circles))
            self._images = cache
        return cache

    def __repr__(self):
        return f"RogerSensors(t={self.t:.4f}, q={self.q}, contact={self.contact})"


class RogerScene(Scene):
    """Roger with the geometry, masses and motor limits of :mod:`course.models.roger`.

    No gravity (the plane is seen from above), world +-2 m, arms free to turn, eyes
    limited to +-pi/2, every motor clipped to its torque-speed line. The ball is a
    fixed (kinematic) circle that only the hands touch; :meth:`place_ball` moves it (it is the
    scene's target: a click in the viewer places it).

    Parameters
    ----------
    q0 : sequence of float, optional
        Initial joint angles (``DOF_NAMES`` order); the home pose by default.
    ball : tuple of float, optional
        Ball position, m; no ball by default.
    torque_limits : bool, optional
        Apply the motors' torque-speed lines (default True).
    substeps : int, optional
        pymunk steps per simulation step.

    Examples
    --------
    >>> scene = RogerScene(ball=(0.8, 0.5))
    >>> s = scene.sense(0.0)
    >>> s.contact, int((s.images[0] == 1).sum()) > 0
    ((False, False), True)
    """

    name = "roger"
    dof_names = R.DOF_NAMES
    dof_units = ("rad",) * 6
    probe_names = ("left_contact_force", "right_contact_force")
    probe_units = ("N", "N")
    bounds = R.WORLD
    target = "ball"
    default_target = (0.8, 0.5)

    def __init__(self, q0=R.HOME, ball=None, torque_limits=True, substeps=1):
        super().__init__()
        self.substeps = substeps
        space = self.space
        space.collision_slop = 1e-4          # pymunk's default (0.1) is meant for pixels, not metres
        static = space.static_body
        # Only the hands and the ball are in the space's shapes: Roger's body, pupils and links
        # are drawn (Scene.decor) but touch nothing, and Chipmunk need not index them.
        body = pymunk.Circle(static, R.R_BASE)
        body.sensor, body.colour = True, "sandybrown"
        self.decor.append(body)
        self.eyes = []
        for side, angle in (("left", q0[0]), ("right", q0[1])):
            eye = pymunk.Body(R.M_EYE, R.I_EYE)
            eye.angle, eye.position = angle, R.eye_position(side)
            pupil = pymunk.Segment(eye, (0, 0), (R.L_EYE, 0), 0.012)
            pupil.sensor, pupil.colour = True, "black"
            self.decor.append(pupil)
            # no pivot: nothing pushes an eye sideways, so it only turns
            space.add(eye, pymunk.RotaryLimitJoint(static, eye, -R.EYE_LIMIT, R.EYE_LIMIT))
            self.eyes.append(eye)
        self.model = replace(R.ARM, i1=MIN_MOMENT, i2=MIN_MOMENT)
        self.links = []
        for side, (i, j), ctype in (("left", (2, 3), _LEFT_HAND), ("right", (4, 5), _RIGHT_HAND)):
            l1, l2, hand = add_two_link_arm(space, self.model, R.shoulder_position(side), (q0[i], q0[j]),
                                            colour="royalblue", hand_radius=R.R_TACTILE, decor=self.decor)
            hand.collision_type = ctype
            hand.filter = pymunk.ShapeFilter(group=1)          # the hands never touch each other
            self.links += [l1, l2]
        self.ball_body = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
        self.ball_body.position = _PARKED
        ball_shape = pymunk.Circle(self.ball_body, R.R_BALL)
        ball_shape.collision_type, ball_shape.colour = _BALL, "red"
        space.add(self.ball_body, ball_shape)
        self.ball = None
        self.contact_force = [0.0, 0.0]
        self._touch = (ContactWatch(space, _LEFT_HAND, _BALL), ContactWatch(space, _RIGHT_HAND, _BALL))
        self.limits = bool(torque_limits)
        self._space_step = step_function(space)
        self._bind()
        if ball is not None:
            self.place_ball(*ball)

    @property
    def contact(self):
        """``[left, right]``: each hand touches the ball (since the step in which the touch began)."""
        return [w.touching for w in self._touch]

    def default_controller(self):
        """Return Roger's look-then-reach behaviour, searching with its eyes when it sees no ball.

        Returns
        -------
        sim.reach.LookAndReach

        Examples
        --------
        >>> RogerScene().default_controller().phase
        'look'
        """
        from .reach import LookAndReach
        return LookAndReach(search=True)

    def set_step(self, dt):
        super().set_step(dt)
        self._bind()

    def place_ball(self, x, y):
        """Put the ball at ``(x, y)`` (m, inside the world and clear of Roger's body).

        Parameters
        ----------
        x, y : float
            Ball centre in m, world frame.

        Returns
        -------
        None

        Raises
        ------
        ValueError
            Outside the world, or overlapping Roger's body.

        Examples
        --------
        >>> scene = RogerScene(); scene.place_ball(0.8, -0.6); scene.ball
        (0.8, -0.6)
        """
        xmin, xmax, ymin, ymax = R.WORLD
        if not (xmin <= x <= xmax and ymin <= y <= ymax):
            raise ValueError(f"ball position ({x:.2f}, {y:.2f}) m is outside the world {R.WORLD}")
        if math.hypot(x, y) < R.R_BASE + R.R_BALL:
            raise ValueError(f"ball position ({x:.2f}, {y:.2f}) m overlaps Roger's body")
        self.ball = (float(x), float(y))
        self.ball_body.position = self.ball

    def place_target(self, x, y):
        """The scene's target is the ball: the same as :meth:`place_ball`.

        Parameters
        ----------
        x, y : float
            Ball centre in m.

        Returns
        -------
        None

        Examples
        --------
        >>> scene = RogerScene(); scene.place_target(0.8, 0.5); scene.ball
        (0.8, 0.5)
        """
        self.place_ball(x, y)

    def target_problem(self, x, y):
        """Say why Roger's look-then-reach cannot touch a ball at ``(x, y)``, or return None.

        Both eyes must centre the ball (they turn at most ``EYE_LIMIT`` either side) before
        Roger triangulates, and the arm nearer the ball must reach its centre.

        Parameters
        ----------
        x, y : float
            Ball centre in m.

        Returns
        -------
        str or None
            The reason, for the user; None when Roger can see and reach the ball there.

        Examples
        --------
        >>> scene = RogerScene()
        >>> scene.target_problem(0.8, -0.63) is None
        True
        >>> scene.target_problem(-0.8, 0.5)
        'Roger cannot look there: the ball is 152 deg off the left eye, and the eyes turn 90 deg at most'
        >>> scene.target_problem(0.2, 1.5)
        'out of reach: the ball is 1.34 m from the left shoulder, the arm reaches 1.00 m'
        """
        for eye in ("left", "right"):
            ex, ey = R.eye_position(eye)
            bearing = math.degrees(math.atan2(y - ey, x - ex))
            if abs(bearing) > math.degrees(R.EYE_LIMIT) - 1.0:
                return (f"Roger cannot look there: the ball is {abs(bearing):.0f} deg off the {eye} eye, "
                        f"and the eyes turn {math.degrees(R.EYE_LIMIT):.0f} deg at most")
        arm = R.choose_arm(x, y)
        sx, sy = R.shoulder_position(arm)
        d, reach = math.hypot(x - sx, y - sy), R.L_ARM1 + R.L_ARM2
        if d > reach:
            return f"out of reach: the ball is {d:.2f} m from the {arm} shoulder, the arm reaches {reach:.2f} m"
        return None

    def remove_ball(self):
        """Take the ball out of the world.

        Returns
        -------
        None
            ``ball`` becomes None and the ball's body is parked out of reach.

        Examples
        --------
        >>> scene = RogerScene(ball=(0.8, 0.5))
        >>> scene.remove_ball(); scene.ball is None
        True
        """
        self.ball = None
        self.ball_body.position = _PARKED

    def _bind(self):
        # Closures over the direct body functions: the hot path of every run (each call saved counts).
        fetch = state_reader(self.space, self.eyes + self.links)     # [angle, rate] per body, one call
        body_torque, write_torques = torque_writer(self.space, self.eyes + self.links)
        clip = R.torque_limiter()
        clip_six = clip.unchecked          # cycle's fast path has checked: six torques, six rates
        limits = self.limits
        lead = self.lead
        space_step, space_handle = self._space_step
        n, h = self.substeps, (self.dt or 1e-3) / self.substeps
        touch_left, touch_right = self._touch
        force = self.contact_force

        def read():
            e1, w1, e2, w2, a, wa, b, wb, c, wc, d, wd = fetch()
            return ([e1 + lead * w1, e2 + lead * w2, a + lead * wa, b - a + lead * (wb - wa), c + lead * wc,
                     d - c + lead * (wd - wc)],
                    [w1, w2, wa, wb - wa, wc, wd - wc])

        def sense(t):
            e1, w1, e2, w2, a, wa, b, wb, c, wc, d, wd = fetch()
            return RogerSensors(t, [e1 + lead * w1, e2 + lead * w2, a + lead * wa, b - a + lead * (wb - wa),
                                    c + lead * wc, d - c + lead * (wd - wc)],
                                [w1, w2, wa, wb - wa, wc, wd - wc],
                                (touch_left.touching, touch_right.touching), (force[0], force[1]), self.ball)

        def actuate(torques, qd=None):
            if len(torques) != 6:
                raise ValueError(f"Roger takes 6 torques ({', '.join(R.DOF_NAMES)}), got {len(torques)}")
            if limits:
                tau = clip(torques, qd if qd is not None else read()[1])
            else:
                tau = [float(v) for v in torques]
            t0, t1, t2, t3, t4, t5 = tau
            body_torque[0] = t0
            body_torque[1] = t1
            body_torque[2] = t2 - t3            # the elbow motor reacts on the upper arm
            body_torque[3] = t3
            body_torque[4] = t4 - t5
            body_torque[5] = t5
            write_torques()
            return tau

        bound_dt = self.dt

        def step(dt):
            if dt != bound_dt:              # a new step length: rebind for it (and use the new functions)
                if dt != self.dt:
                    self.set_step(dt)
                self.step(dt)
                return
            if n == 1:
                space_step(space_handle, h)
            else:
                for _ in range(n):
                    space_step(space_handle, h)
            self.time += dt
            # contact forces of this step: impulse over the (last) pymunk step
            force[0] = touch_left.impulse() / h if touch_left.touching else 0.0
            force[1] = touch_right.impulse() / h if touch_right.touching else 0.0

        def cycle(torques, qd, dt):
            # actuate, probe and step in one call (the runner's hot path): the same code as above
            if dt != bound_dt or len(torques) != 6 or n != 1:
                applied = actuate(torques, qd)
                probes = (force[0], force[1])
                self.step(dt)
                return applied, probes
            tau = clip_six(torques, qd) if limits else [float(v) for v in torques]
            t0, t1, t2, t3, t4, t5 = tau
            body_torque[0] = t0
            body_torque[1] = t1
            body_torque[2] = t2 - t3
            body_torque[3] = t3
            body_torque[4] = t4 - t5
            body_torque[5] = t5
            write_torques()
            probes = (force[0], force[1])
            space_step(space_handle, h)
            self.time += dt
            force[0] = touch_left.impulse() / h if touch_left.touching else 0.0
            force[1] = touch_right.impulse() / h if touch_right.touching else 0.0
            return tau, probes

        self.read, self.sense, self.actuate, self.step, self.cycle = read, sense, actuate, step, cycle

    def read(self):  # replaced per instance by _bind (kept for the documentation)
        """Return ``(q, qd)`` in ``DOF_NAMES`` order."""
        raise AssertionError("bound in __init__")

    def actuate(self, torques, qd=None):
        """Clip ``torques`` to the motors' torque-speed lines and apply them; return the clipped ones."""
        raise AssertionError("bound in __init__")

    def step(self, dt):
        """Advance by ``dt`` and take the contact forces of the step."""
        raise AssertionError("bound in __init__")

    def sense(self, t):  # replaced per instance by _bind
        """Return a :class:`RogerSensors` reading at time ``t``."""
        raise AssertionError("bound in __init__")

    def probe(self):
        f = self.contact_force
        return (f[0], f[1])

    def draw_items(self):
        items = super().draw_items()
        if self.ball is None:
            items = [it for it in items if not (it[0] == "circle" and it[1] == _PARKED)]
        return items
