"""The fixed-step runner: physics every ``dt``, the controller every control period, readings delayed."""
from __future__ import annotations

import gc
from collections import deque

from .recorder import Recorder

__all__ = ["run", "Simulation"]


class Simulation:
    """A scene, a controller and the runner's state, advanced a number of steps at a time.

    Viewers use it to step a scene frame by frame without resetting the delay line or
    the control-period phase; :func:`run` is the one-shot form.

    Parameters
    ----------
    scene, controller, dt, control_period, latency, recorder
        As for :func:`run`.

    Examples
    --------
    >>> from sim.direct_drive import DirectDriveScene
    >>> simulation = Simulation(DirectDriveScene(), lambda t, s: [0.1], control_period=2)
    >>> _ = simulation.advance(5); _ = simulation.advance(5); len(simulation.recorder)
    10
    """

    def __init__(self, scene, controller, dt=1e-3, control_period=1, latency=0, recorder=None):
        if control_period < 1 or int(control_period) != control_period:
            raise ValueError(f"control_period must be a positive whole number of steps, got {control_period!r}")
        if latency < 0 or int(latency) != latency:
            raise ValueError(f"latency must be a whole number of control periods >= 0, got {latency!r}")
        self.scene, self.controller, self.dt = scene, controller, dt
        self.control_period, self.latency = int(control_period), int(latency)
        self.recorder = recorder if recorder is not None else Recorder(
            scene.dof_names, scene.dof_units, scene.probe_names, scene.probe_units, title=scene.name)
        self.delay = deque(maxlen=self.latency + 1)
        self.torques = [0.0] * len(scene.dof_names)
        self.reference = None
        self.steps = 0
        scene.set_step(dt)

    def advance(self, n_steps, events=None):
        """Advance the simulation by ``n_steps`` steps, continuing the delay line and control phase.

        Parameters
        ----------
        n_steps : int
            Number of physics steps of length ``dt`` to take.
        events : dict of int to callable, optional
            Maps a step number, counted from this call's first step, to ``f(scene)``, called
            before that step (and marked in the recorder under the function's name).

        Returns
        -------
        Recorder
            The simulation's recorder, now ``n_steps`` rows longer.

        Examples
        --------
        >>> from sim.direct_drive import DirectDriveScene
        >>> simulation = Simulation(DirectDriveScene(), lambda t, s: [0.1])
        >>> rec = simulation.advance(3, events={1: lambda scene: None})
        >>> len(rec), rec.events[0][1]
        (3, '<lambda>')
        """
        # The loop makes no reference cycles, but its many small lists would start the cyclic
        # collector every few hundred steps, and each collection walks the growing recorder.
        collecting = gc.isenabled()
        gc.disable()
        try:
            self._loop(int(n_steps), events or {})
        finally:
            if collecting:
                gc.enable()
        return self.recorder

    def _loop(self, n_steps, events):
        scene, controller, dt, delay = self.scene, self.controller, self.dt, self.delay
        rec = self.recorder
        # local names: this loop is the simulator's hot path
        read, sense, cycle = scene.read, scene.sense, scene.cycle
        append = rec.rows.append
        rec._arrays = None
        period, latency, k0 = self.control_period, self.latency, self.steps
        torques, reference = self.torques, self.reference
        t0 = scene.time
        if period == 1 and not latency and not events:
            # the common case written out: a reading, a controller call and a step at every step
            for k in range(n_steps):
                t = t0 + k * dt
                reading = sense(t)
                torques = controller(t, reading)
                now = getattr(controller, "reference", None)
                if now is None:
                    reference = None
                elif type(now) is not list or now != reference:
                    reference = list(now)      # a copy only when it changes: the rows share it until then
                q, qd = reading.q, reading.qd
                # the torques computed from this step's reading act during this step (see Scene)
                applied, probes = cycle(torques, qd, dt)
                append((t, q, qd, reference, applied, probes))
        else:
            for k in range(n_steps):
                t = t0 + k * dt
                if events and k in events:
                    events[k](scene)
                    rec.mark(t, getattr(events[k], "__name__", "event"))
                if (k0 + k) % period == 0:
                    reading = sense(t)
                    if latency:
                        delay.append(reading)
                        torques = controller(t, delay[0])
                    else:
                        torques = controller(t, reading)
                    now = getattr(controller, "reference", None)
                    if now is None:
                        reference = None
                    elif type(now) is not list or now != reference:
                        reference = list(now)
                    q, qd = reading.q, reading.qd
                else:
                    q, qd = read()
                applied, probes = cycle(torques, qd, dt)
                append((t, q, qd, reference, applied, probes))
        self.steps += n_steps
        self.torques, self.reference = torques, reference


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
    simulation = Simulation(scene, controller, dt, control_period, latency, recorder)
    return simulation.advance(int(round(seconds / dt)), events)
