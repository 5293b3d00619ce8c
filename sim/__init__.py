"""The course simulator: pymunk scenes of the course's models, a fixed-step runner and a recorder.

Build a scene, pick a controller, run it::

    from sim import run, scenes
    from sim.controllers import PD
    rec = run(scenes.build("direct_drive"), PD([1.0], [0.1], [1.0]), seconds=2.0)
    rec.plot("actual")
"""
from .recorder import Recorder
from .runner import Simulation, run
from .scene import Scene, Sensors

__all__ = ["Recorder", "Simulation", "run", "Scene", "Sensors"]
