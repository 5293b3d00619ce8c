"""Scene: Roger-the-Crab, two two-link arms and two pan-only eyes around a fixed body, and a ball."""
from __future__ import annotations

import math

import pymunk
from pymunk._chipmunk import lib as _cp

from course.models import roger as R

from .scene import Scene, Sensors
from .two_link_arm import add_two_link_arm, MIN_MOMENT
from dataclasses import replace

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

    __slots__ = ()

    def __init__(self, t, q, qd, contact, contact_force, ball):
        # written out (no **kwargs): one of these is made every control period
        self.t, self.q, self.qd = t, q, qd
        d = self.__dict__
        d["contact"], d["contact_force"], d["_ball"] = contact, contact_force, ball

    @property
    def images(self):
        cache = self.__dict__.get("_images")
        if cache is None:
            q, ball = self.q, self.__dict__["_ball"]
            hands = R.hand_positions(q)
            circles = [(R.HAND, hands[0], R.R_TACTILE), (R.HAND, hands[1], R.R_TACTILE)]
            if ball is not None:
                circles.append((R.BALL, ball, R.R_BALL))
            cache = (R.eye_image(R.eye_position("left"), q[0], circles),
                     R.eye_image(R.eye_position("right"), q[1], circles))
            self.__dict__["_images"] = cache
        return cache

    def __repr__(self):
        return f"RogerSensors(t={self.t:.4f}, q={self.q}, contact={self.contact})"


class RogerScene(Scene):
    """Roger with the geometry, masses and motor limits of :mod:`course.models.roger`.

    No gravity (the plane is seen from above), world +-2 m, arms free to turn, eyes
    limited to +-pi/2, every motor clipped to its torque-speed line. The ball is a
    fixed (kinematic) circle that the hands touch; :meth:`place_ball` moves it.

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

    def __init__(self, q0=R.HOME, ball=None, torque_limits=True, substeps=1):
        super().__init__()
        self.substeps = substeps
        space = self.space
        space.collision_slop = 1e-4          # pymunk's default (0.1) is meant for pixels, not metres
        static = space.static_body
        body = pymunk.Circle(static, R.R_BASE)
        body.sensor, body.colour = True, "sandybrown"
        space.add(body)
        self.eyes = []
        for side, angle in (("left", q0[0]), ("right", q0[1])):
            eye = pymunk.Body(R.M_EYE, R.I_EYE)
            eye.angle, eye.position = angle, R.eye_position(side)
            pupil = pymunk.Segment(eye, (0, 0), (R.L_EYE, 0), 0.012)
            pupil.sensor, pupil.colour = True, "black"
            space.add(eye, pupil, pymunk.PivotJoint(static, eye, eye.position),
                      pymunk.RotaryLimitJoint(static, eye, -R.EYE_LIMIT, R.EYE_LIMIT))
            self.eyes.append(eye)
        self.model = replace(R.ARM, i1=MIN_MOMENT, i2=MIN_MOMENT)
        self.links = []
        for side, (i, j), ctype in (("left", (2, 3), _LEFT_HAND), ("right", (4, 5), _RIGHT_HAND)):
            l1, l2, hand = add_two_link_arm(space, self.model, R.shoulder_position(side), (q0[i], q0[j]),
                                            colour="royalblue", hand_radius=R.R_TACTILE)
            hand.collision_type = ctype
            hand.filter = pymunk.ShapeFilter(group=1)   # Roger's parts never collide with each other
            self.links += [l1, l2]
        self.ball_body = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
        self.ball_body.position = _PARKED
        ball_shape = pymunk.Circle(self.ball_body, R.R_BALL)
        ball_shape.collision_type, ball_shape.colour = _BALL, "red"
        space.add(self.ball_body, ball_shape)
        self.ball = None
        self.contact = [False, False]
        self.contact_force = [0.0, 0.0]
        for k, ctype in enumerate((_LEFT_HAND, _RIGHT_HAND)):
            space.on_collision(ctype, _BALL, begin=self._touch(k, True), separate=self._touch(k, False),
                               post_solve=self._push(k))
        self.limits = bool(torque_limits) or None
        self._bind()
        if ball is not None:
            self.place_ball(*ball)

    # contact callbacks (pymunk calls them during the step)
    def _touch(self, k, state):
        def callback(arbiter, space, data):
            self.contact[k] = state
            if not state:
                self.contact_force[k] = 0.0
        return callback

    def _push(self, k):
        forces = self.contact_force

        def callback(arbiter, space, data):
            forces[k] = arbiter.total_impulse.length / self._h
        return callback

    _h = R.DT

    def step(self, dt):
        n = self.substeps
        self._h = h = dt / n
        if self._direct_step is None:
            # the first step goes through pymunk (it checks the bodies it has not seen yet)
            for _ in range(n):
                self.space.step(h)
            self._direct_step = _cp.cpSpaceStep
        else:
            # Roger's collision callbacks never add or remove objects, so Chipmunk can be
            # stepped directly, without pymunk's bookkeeping around it.
            ptr, direct = self.space._space, self._direct_step
            for _ in range(n):
                direct(ptr, h)
        self.time += dt

    _direct_step = None

    def place_ball(self, x, y):
        """Put the ball at ``(x, y)`` (m, inside the world and clear of Roger's body)."""
        xmin, xmax, ymin, ymax = R.WORLD
        if not (xmin <= x <= xmax and ymin <= y <= ymax):
            raise ValueError(f"ball position ({x}, {y}) is outside the world {R.WORLD}")
        if math.hypot(x, y) < R.R_BASE + R.R_BALL:
            raise ValueError(f"ball position ({x}, {y}) overlaps Roger's body")
        self.ball = (float(x), float(y))
        self.ball_body.position = self.ball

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
        # Closures over Chipmunk accessors: the hot path of every run.
        set_t = _cp.cpBodySetTorque
        clip = R.motor_torque_limits
        limits = self.limits

        get_a, get_w = _cp.cpBodyGetAngle, _cp.cpBodyGetAngularVelocity
        p1, p2, pa, pb, pc, pd = (b._body for b in self.eyes + self.links)

        def read():
            e1, e2, a, b, c, d = get_a(p1), get_a(p2), get_a(pa), get_a(pb), get_a(pc), get_a(pd)
            w1, w2, wa, wb, wc, wd = get_w(p1), get_w(p2), get_w(pa), get_w(pb), get_w(pc), get_w(pd)
            return [e1, e2, a, b - a, c, d - c], [w1, w2, wa, wb - wa, wc, wd - wc]

        def actuate(torques, qd=None):
            if len(torques) != 6:
                raise ValueError(f"Roger takes 6 torques ({', '.join(R.DOF_NAMES)}), got {len(torques)}")
            if limits is None:
                tau = [float(v) for v in torques]
            else:
                if qd is None:
                    qd = read()[1]
                tau = clip(torques, qd)
            set_t(p1, tau[0])
            set_t(p2, tau[1])
            set_t(pa, tau[2] - tau[3])            # the elbow motor reacts on the upper arm
            set_t(pb, tau[3])
            set_t(pc, tau[4] - tau[5])
            set_t(pd, tau[5])
            return tau

        self.read, self.actuate = read, actuate

    def read(self):  # replaced per instance by _bind (kept for the documentation)
        """Return ``(q, qd)`` in ``DOF_NAMES`` order."""
        raise AssertionError("bound in __init__")

    def actuate(self, torques, qd=None):
        """Clip ``torques`` to the motors' torque-speed lines and apply them; return the clipped ones."""
        raise AssertionError("bound in __init__")

    def sense(self, t):
        q, qd = self.read()
        c, f = self.contact, self.contact_force
        return RogerSensors(t, q, qd, (c[0], c[1]), (f[0], f[1]), self.ball)

    def probe(self):
        return (self.contact_force[0], self.contact_force[1])

    def draw_items(self):
        items = super().draw_items()
        if self.ball is None:
            items = [it for it in items if not (it[0] == "circle" and it[1] == _PARKED)]
        return items
