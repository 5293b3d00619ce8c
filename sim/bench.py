"""What the lab bench shows of a running scene, as plain numbers: phase, arm, eye images, estimate, gains.

The pygame window (:mod:`sim.viewer`), the Jupyter viewer (:mod:`sim.notebook`) and the session
log (:mod:`sim.session`) all read a scene through :func:`bench_state`, so they show the same thing.
No drawing library is imported here.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

__all__ = ["BenchState", "bench_state", "wrapped_errors"]


@dataclass(frozen=True)
class BenchState:
    """A snapshot of a scene and its controller, for display.

    Parameters
    ----------
    t : float
        Simulated time, s.
    q : tuple of float
        Joint angles (the scene's ``dof_names`` order), in the scene's units.
    errors : tuple of float or None
        ``reference - q`` per joint, angles wrapped to ``[-pi, pi)``; None when the controller
        has no ``reference``.
    phase : str or None
        The controller's phase (``"look"``, ``"reach"``, ``"touch"``), None when it has none.
    arm : str or None
        The arm chosen (``"left"``/``"right"``), None before a reach.
    estimate : tuple of float or None
        The triangulated ball position, m.
    ball : tuple of float or None
        The true ball position, m.
    images : tuple of numpy.ndarray or None
        ``(left, right)`` eye images (labels 0 background, 1 ball, 2 hand), None for scenes
        without eyes.
    contact_force : tuple of float or None
        Contact force on each hand, N (None for scenes without touch).
    gains : dict or None
        The controller's ``gains`` (``{"eye": (kp, kd), "arm": (kp, kd)}`` for Roger).

    Examples
    --------
    >>> BenchState(0.0, (0.0,), None, None, None, None, None, None, None, None).phase is None
    True
    """

    t: float
    q: tuple
    errors: tuple | None
    phase: str | None
    arm: str | None
    estimate: tuple | None
    ball: tuple | None
    images: tuple | None
    contact_force: tuple | None
    gains: dict | None

    @property
    def estimate_error(self):
        """Distance from the estimate to the true ball, m (None without both).

        Returns
        -------
        float or None

        Examples
        --------
        >>> round(BenchState(0, (), None, None, None, (0.8, 0.5), (0.8, 0.53), None, None, None).estimate_error, 3)
        0.03
        """
        if self.estimate is None or self.ball is None:
            return None
        return math.dist(self.estimate, self.ball)


def wrapped_errors(reference, q, units):
    """Return ``reference - q`` per joint, angles (unit ``"rad"``) wrapped to ``[-pi, pi)``.

    Parameters
    ----------
    reference, q : sequence of float
        Setpoints and positions, one per degree of freedom.
    units : sequence of str
        The unit of each degree of freedom; only ``"rad"`` ones are wrapped.

    Returns
    -------
    tuple of float

    Examples
    --------
    >>> [round(e, 3) for e in wrapped_errors([3.0, 1.0], [-3.0, 0.5], ("rad", "m"))]
    [-0.283, 0.5]
    """
    out = []
    for r, x, unit in zip(reference, q, units):
        e = float(r) - float(x)
        if unit == "rad":
            e = (e + math.pi) % (2 * math.pi) - math.pi
        out.append(e)
    return tuple(out)


def bench_state(scene, controller):
    """Read what the bench shows from ``scene`` and ``controller`` now.

    Parameters
    ----------
    scene : sim.scene.Scene
        Any scene; Roger's adds eye images, the ball and contact forces.
    controller : callable
        The scene's controller; its ``reference``, ``phase``, ``arm``, ``estimate`` and ``gains``
        are read when it has them.

    Returns
    -------
    BenchState

    Examples
    --------
    >>> from sim.roger import RogerScene
    >>> scene = RogerScene(ball=(0.8, 0.5))
    >>> state = bench_state(scene, scene.default_controller())
    >>> state.phase, state.ball, [int((image == 1).sum()) > 0 for image in state.images]
    ('look', (0.8, 0.5), [True, True])
    """
    q, _ = scene.read()
    reference = getattr(controller, "reference", None)
    errors = None if reference is None else wrapped_errors(reference, q, scene.dof_units)
    images = force = None
    if hasattr(scene, "eyes"):             # Roger: what the eyes see from the current pose
        images = tuple(scene.sense(scene.time).images)
    if hasattr(scene, "contact_force"):
        force = tuple(float(f) for f in scene.contact_force)
    estimate = getattr(controller, "estimate", None)
    gains = getattr(controller, "gains", None)
    return BenchState(
        t=float(scene.time), q=tuple(float(v) for v in q), errors=errors,
        phase=getattr(controller, "phase", None), arm=getattr(controller, "arm", None),
        estimate=None if estimate is None else (float(estimate[0]), float(estimate[1])),
        ball=getattr(scene, "ball", None), images=images, contact_force=force,
        gains=dict(gains) if isinstance(gains, dict) else None)
