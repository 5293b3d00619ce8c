"""The fixed-step runner: physics every ``dt``, the controller every control period, readings delayed."""
from __future__ import annotations

from collections import deque

from .recorder import Recorder

__all__ = ["run"]


def run(scene, controller, seconds, dt=1e-3, control_period=1, latency=0, recorder=None, events=None):
    """Simulate ``scene`` under ``controller`` for ``seconds`` and record every step.

    Every ``control_period`` steps the scene is read and the controller is called as
    ``controller(t, sensors) -> torques`` with the reading taken ``latency`` periods
    earlier (the first reading while the delay line fills). The torques are held until
    the next call (zero-order hold) and applied, through the scene's motor limits, at
    every step. If the controller has an attribute ``reference`` (a sequence per DOF)
    it is recorded after each call, so the recorder can show errors.

    Parameters
    ----------
    scene : sim.scene.Scene
        A freshly built scene (scenes are not copied; build a new one per run).
    controller : callable
        ``controller(t, sensors)`` returning one torque per DOF (N m), in ``scene.dof_names`` order.
    seconds : float
        Duration in s.
    dt : float, optional
        Physics step in s (1 ms by default).
    control_period : int, optional
        Steps between controller calls.
    latency : int, optional
        Delay of the readings, in control periods.
    recorder : sim.Recorder, optional
        Recorder to append to (a new one by default).
    events : dict of int to callable, optional
        ``{step: f(scene)}`` run before that step (for example placing a ball).

    Returns
    -------
    sim.Recorder
        The time history.

    Examples
    --------
    >>> from sim.direct_drive import DirectDriveScene
    >>> rec = run(DirectDriveScene(inertia=1.0, damping=2.0), lambda t, s: [1.0 * (1.0 - s.q[0])], 0.01)
    >>> len(rec)
    10
    """
    if control_period < 1 or int(control_period) != control_period:
        raise ValueError(f"control_period must be a positive whole number of steps, got {control_period!r}")
    if latency < 0 or int(latency) != latency:
        raise ValueError(f"latency must be a whole number of control periods >= 0, got {latency!r}")
    n_steps = int(round(seconds / dt))
    rec = recorder if recorder is not None else Recorder(
        scene.dof_names, scene.dof_units, scene.probe_names, scene.probe_units, title=scene.name)
    events = events or {}
    delay = deque(maxlen=latency + 1)
    torques = [0.0] * len(scene.dof_names)
    reference = None
    t0 = scene.time
    # local names: this loop is the simulator's hot path
    read, actuate, sense, probe, step = scene.read, scene.actuate, scene.sense, scene.probe, scene.step
    append = rec.rows.append
    rec._arrays = None
    has_probe = bool(scene.probe_names)
    period = int(control_period)
    for k in range(n_steps):
        t = t0 + k * dt
        if k in events:
            events[k](scene)
            rec.mark(t, getattr(events[k], "__name__", "event"))
        if k % period == 0:
            reading = sense(t)
            delay.append(reading)
            torques = controller(t, delay[0])
            reference = getattr(controller, "reference", None)
            if reference is not None:
                reference = list(reference)
            q, qd = reading.q, reading.qd
        else:
            q, qd = read()
        applied = actuate(torques, qd)
        append((t, q, qd, reference, applied, probe() if has_probe else ()))
        step(dt)
    return rec
