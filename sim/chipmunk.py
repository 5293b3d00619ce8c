"""The one module that reaches past pymunk's public API into Chipmunk, for the simulator's hot path.

pymunk's properties cost about three times a direct Chipmunk call, ``Space.step`` adds about a
microsecond of bookkeeping, and a Python ``post_solve`` callback costs about three microseconds
per contact and step; at Roger's 1 kHz these decide whether a run is 80 or 150 times real time.
Everything that needs more than the public API is here, used on the pymunk version it was checked
against (:data:`TESTED_PYMUNK_VERSION`). On any other version the same functions fall back to the
public API: slower, never wrong. ``tests/sim/test_chipmunk.py`` fails on a pymunk upgrade until
this file has been checked against the new version and the constant raised.

What is used: ``pymunk._chipmunk.lib`` (``cpBodyGetAngle``, ``cpBodyGetAngularVelocity``,
``cpBodySetTorque``, ``cpSpaceStep``, ``cpArbiterTotalImpulse``, ``cpSpaceEachBody`` with
``pmSpaceBodyGetIteratorFuncBatched``), ``pymunk._chipmunk.ffi``, ``Body._body``, ``Space._space``,
``Arbiter._arbiter`` and ``pymunk.batch.Buffer._float_arr``/``_int_arr`` (the batch module's own
machinery, called without its per-call set-up).
"""
from __future__ import annotations

import math
import operator

import pymunk

__all__ = ["TESTED_PYMUNK_VERSION", "DIRECT", "body_functions", "body_accessors", "state_reader", "torque_writer",
           "step_function",
           "stepper",
           "ContactWatch"]

#: The pymunk version the direct calls below were checked against.
TESTED_PYMUNK_VERSION = "7.3.1"

try:
    from pymunk._chipmunk import ffi as _ffi, lib as _lib
except ImportError:                       # pragma: no cover - a pymunk without its cffi module
    _ffi = _lib = None

#: True when the direct Chipmunk calls are used (the tested pymunk), False on the public-API fallback.
DIRECT = _lib is not None and pymunk.version == TESTED_PYMUNK_VERSION


def _set_torque(body, value):
    body.torque = value


def body_functions(bodies, direct=None):
    """Return handles for ``bodies`` and the three functions that read and drive them.

    Parameters
    ----------
    bodies : sequence of pymunk.Body
        The bodies, in the order of the handles.
    direct : bool, optional
        Use the direct Chipmunk calls; :data:`DIRECT` by default (False forces the public API).

    Returns
    -------
    handles : list
        One handle per body, to pass to the functions (keep the bodies alive as long as the handles).
    get_angle, get_rate : callable
        ``get_angle(handle) -> float`` (rad) and ``get_rate(handle) -> float`` (rad/s).
    set_torque : callable
        ``set_torque(handle, value)`` sets the body's torque for the next step (N m).

    Examples
    --------
    >>> body = pymunk.Body(1.0, 1.0); body.angle, body.angular_velocity = 0.5, 2.0
    >>> (h,), get_angle, get_rate, set_torque = body_functions([body])
    >>> get_angle(h), get_rate(h)
    (0.5, 2.0)
    >>> set_torque(h, 3.0); body.torque
    3.0
    """
    if DIRECT if direct is None else direct:
        return ([b._body for b in bodies], _lib.cpBodyGetAngle, _lib.cpBodyGetAngularVelocity,
                _lib.cpBodySetTorque)
    return list(bodies), operator.attrgetter("angle"), operator.attrgetter("angular_velocity"), _set_torque


def body_accessors(bodies, direct=None):
    """Return ``(angles, rates, set_torques)`` functions over a list of bodies.

    Parameters
    ----------
    bodies : sequence of pymunk.Body
        Bodies, in the order the functions use.
    direct : bool, optional
        As for :func:`body_functions`.

    Returns
    -------
    tuple of callable
        ``angles() -> list`` (rad), ``rates() -> list`` (rad/s), ``set_torques(values)`` (N m).

    Examples
    --------
    >>> b = pymunk.Body(1.0, 1.0); b.angle = 0.5
    >>> angles, rates, set_torques = body_accessors([b])
    >>> angles(), rates()
    ([0.5], [0.0])
    >>> set_torques([2.0]); b.torque
    2.0
    """
    handles, get_a, get_w, set_t = body_functions(bodies, direct)
    keep = list(bodies)

    def angles():
        return [get_a(p) for p in handles]

    def rates():
        return [get_w(p) for p in handles]

    def set_torques(values):
        for p, v in zip(handles, values):
            set_t(p, v)

    angles.bodies = rates.bodies = set_torques.bodies = keep     # the handles need the bodies alive
    return angles, rates, set_torques


def state_reader(space, bodies, direct=None):
    """Return ``fetch()``, which reads the angle and rate of every body in ``bodies`` at once.

    The direct form gets the state of all the space's bodies in one Chipmunk call (pymunk's batch
    machinery). It needs ``bodies`` to be the first bodies added to the space, in that order, and
    the space to lose no body afterwards; otherwise (or on the public-API fallback) the bodies are
    read one by one.

    Parameters
    ----------
    space : pymunk.Space
        The space holding the bodies.
    bodies : sequence of pymunk.Body
        The bodies to read.
    direct : bool, optional
        As for :func:`body_functions`.

    Returns
    -------
    callable
        ``fetch() -> list``: ``[angle_0, rate_0, angle_1, rate_1, ...]`` (rad, rad/s).

    Examples
    --------
    >>> space = pymunk.Space()
    >>> a, b = pymunk.Body(1.0, 1.0), pymunk.Body(1.0, 1.0); b.angle, b.angular_velocity = 0.5, 2.0
    >>> space.add(a, b)
    >>> state_reader(space, [a, b])()
    [0.0, 0.0, 0.5, 2.0]
    """
    bodies = list(bodies)
    n = 2 * len(bodies)

    def one_by_one():
        out = []
        for b in bodies:
            out += (b.angle, b.angular_velocity)
        return out
    if not (DIRECT if direct is None else direct):
        return one_by_one
    from pymunk import batch

    buffer = batch.Buffer()
    order = batch.BodyFields.BODY_ID | batch.BodyFields.ANGLE
    batch.get_space_bodies(space, order, buffer)
    ids = list(memoryview(buffer.int_buf()).cast("P"))
    if ids[:len(bodies)] != [b.id for b in bodies]:
        return one_by_one
    data = _ffi.new("pmBatchedData *")
    data.fields = (batch.BodyFields.ANGLE | batch.BodyFields.ANGULAR_VELOCITY).value
    data.floatArray, data.intArray = buffer._float_arr, buffer._int_arr
    floats = buffer._float_arr             # Chipmunk owns (and may grow) its array: read .arr each time
    each, iterator, handle, unpack = (_lib.cpSpaceEachBody, _ffi.addressof(_lib, "pmSpaceBodyGetIteratorFuncBatched"),
                                      space._space, _ffi.unpack)

    def fetch():
        floats.num = 0
        each(handle, iterator, data)
        return unpack(floats.arr, n)
    fetch.keep = (space, buffer, data)
    return fetch


def torque_writer(space, bodies, direct=None):
    """Return ``(torques, write)``: fill ``torques[i]`` for ``bodies[i]``, then ``write()`` sets them all.

    The direct form sets the torque of every body of the space in one Chipmunk call (pymunk's
    batch machinery); ``bodies`` must be the first bodies added to the space, in that order, and
    the space must gain or lose no body afterwards. Otherwise (or on the public-API fallback) the
    torques are set one by one.

    Parameters
    ----------
    space : pymunk.Space
        The space holding the bodies.
    bodies : sequence of pymunk.Body
        The bodies to drive.
    direct : bool, optional
        As for :func:`body_functions`.

    Returns
    -------
    torques : array.array of float
        One entry per body of ``bodies`` (and zeros after them for the space's other bodies), N m.
    write : callable
        ``write()`` applies them for the next step.

    Examples
    --------
    >>> space = pymunk.Space()
    >>> a, b = pymunk.Body(1.0, 1.0), pymunk.Body(1.0, 1.0); space.add(a, b)
    >>> torques, write = torque_writer(space, [a, b])
    >>> torques[0], torques[1] = 1.5, -2.0; write()
    >>> a.torque, b.torque
    (1.5, -2.0)
    """
    import array

    bodies = list(bodies)
    if DIRECT if direct is None else direct:
        from pymunk import batch

        buffer = batch.Buffer()
        batch.get_space_bodies(space, batch.BodyFields.BODY_ID, buffer)
        ids = list(memoryview(buffer.int_buf()).cast("P"))
        if ids[:len(bodies)] == [b.id for b in bodies]:
            torques = array.array("d", [0.0] * len(ids))     # one per body of the space, in its order
            buffer.set_float_buf(torques)
            data = _ffi.new("pmBatchedData *")
            data.fields = batch.BodyFields.TORQUE.value
            data.floatArray, data.intArray = buffer._float_arr, buffer._int_arr
            floats = buffer._float_arr
            each, iterator, handle = (_lib.cpSpaceEachBody, _ffi.addressof(_lib, "pmSpaceBodySetIteratorFuncBatched"),
                                      space._space)

            def write():
                floats.num = 0          # the iterator reads from the start of the array
                each(handle, iterator, data)
            write.keep = (space, buffer, data, torques)
            return torques, write
    torques = array.array("d", [0.0] * len(bodies))

    def write_one_by_one():
        for body, value in zip(bodies, torques):
            body.torque = value
    return torques, write_one_by_one


def step_function(space, direct=None):
    """Return ``(step, handle)``: ``step(handle, h)`` advances ``space`` by ``h`` seconds.

    The direct form calls Chipmunk without pymunk's bookkeeping around it (the checks of new
    bodies, objects added from callbacks), so the space must be complete when this is called and
    its callbacks must not add or remove anything; the checks run once here.

    Parameters
    ----------
    space : pymunk.Space
        A space that gains no bodies, shapes or constraints from now on.
    direct : bool, optional
        As for :func:`body_functions`.

    Returns
    -------
    step : callable
        ``step(handle, h)``, ``h`` in s.
    handle
        What ``step`` takes (keep the space alive as long as the handle).

    Examples
    --------
    >>> space = pymunk.Space()
    >>> body = pymunk.Body(1.0, 1.0); body.angular_velocity = 2.0; space.add(body)
    >>> step, handle = step_function(space); step(handle, 0.25)
    >>> body.angle
    0.5
    """
    space.step(0.0)                 # pymunk checks the bodies it has not seen (Chipmunk skips dt = 0)
    if DIRECT if direct is None else direct:
        return _lib.cpSpaceStep, space._space
    return pymunk.Space.step, space


def stepper(space, direct=None):
    """Return ``step(h)``, which advances ``space`` by ``h`` seconds (see :func:`step_function`).

    Parameters
    ----------
    space : pymunk.Space
        A space that gains no bodies, shapes or constraints from now on.
    direct : bool, optional
        As for :func:`body_functions`.

    Returns
    -------
    callable
        ``step(h)``, ``h`` in s.

    Examples
    --------
    >>> space = pymunk.Space()
    >>> body = pymunk.Body(1.0, 1.0); body.angular_velocity = 2.0; space.add(body)
    >>> step = stepper(space); step(0.25)
    >>> body.angle
    0.5
    """
    step, handle = step_function(space, direct)

    def step_space(h):
        step(handle, h)
    step_space.space = space        # keeps the space (and so the handle) alive
    return step_space


class ContactWatch:
    """Touch between two collision types: whether they touch, and the contact impulse of the last step.

    ``begin`` and ``separate`` callbacks keep the state (they run only when a touch starts or
    ends). The impulse is read after each step from the arbiter of the touching pair, which
    Chipmunk keeps at one address from ``begin`` to ``separate``; on the public-API fallback a
    ``post_solve`` callback stores it instead. One watch assumes one touching pair at a time.

    Parameters
    ----------
    space : pymunk.Space
        The space.
    type_a, type_b : int
        The two collision types.
    direct : bool, optional
        As for :func:`body_functions`.

    Attributes
    ----------
    touching : bool
        The two types touch (since the step in which ``begin`` ran).

    Examples
    --------
    A ball of 1 kg falls on the floor and rests there: the floor holds its weight.

    >>> space = pymunk.Space(); space.gravity = (0.0, -10.0)
    >>> floor = pymunk.Segment(space.static_body, (-1.0, 0.0), (1.0, 0.0), 0.0); floor.collision_type = 2
    >>> body = pymunk.Body(1.0, 1.0); body.position = (0.0, 0.2)
    >>> ball = pymunk.Circle(body, 0.1); ball.collision_type = 1
    >>> space.add(floor, body, ball)
    >>> watch = ContactWatch(space, 1, 2)
    >>> for _ in range(100):
    ...     space.step(0.01)
    >>> watch.touching, round(watch.impulse() / 0.01, 3)
    (True, 10.0)
    """

    def __init__(self, space, type_a, type_b, direct=None):
        self.direct = DIRECT if direct is None else direct
        self.touching = False
        self._arbiter = None
        self._impulse = 0.0
        if self.direct:
            self._total = _lib.cpArbiterTotalImpulse
            space.on_collision(type_a, type_b, begin=self._begin, separate=self._separate)
        else:
            space.on_collision(type_a, type_b, begin=self._begin, separate=self._separate,
                               post_solve=self._post_solve)

    def _begin(self, arbiter, space, data):
        self.touching = True
        if self.direct:
            self._arbiter = arbiter._arbiter

    def _separate(self, arbiter, space, data):
        self.touching = False
        self._arbiter = None
        self._impulse = 0.0

    def _post_solve(self, arbiter, space, data):
        self._impulse = arbiter.total_impulse.length

    def impulse(self):
        """Return the magnitude of the contact impulse of the last step (0 when not touching).

        Returns
        -------
        float
            N s; divided by the step length it is the contact force in N.

        Examples
        --------
        >>> ContactWatch(pymunk.Space(), 1, 2).impulse()
        0.0
        """
        ptr = self._arbiter
        if ptr is None:
            return self._impulse
        v = self._total(ptr)
        return math.hypot(v.x, v.y)
