"""The course simulator: pymunk scenes of the course's models, a fixed-step runner and a recorder.

Modules
-------
``scene``         the :class:`Scene` contract (``read``, ``actuate``, ``sense``, ``step``) and :class:`Sensors`
``simulation``    :func:`run` and :class:`Simulation`: fixed ``dt``, a control period, a latency in periods
``recorder``      :class:`Recorder`: reference, actual, error, torque of every DOF; CSV and plots
``controllers``   independent-joint :class:`~sim.controllers.PD`, :class:`~sim.controllers.ComputedTorquePD`
``direct_drive``  rotor J against a damper B
``dc_motor``      DC motor (R, L, back-emf) through a gearbox to a load, commanded in volts
``tendon_finger`` two motors, two elastic tendons with pretension, one joint; friction
``two_link_arm``  two links with point masses at their ends
``roger``         Roger-the-Crab: two arms, two pan-only eyes with 128-pixel images, a ball, touch
``reach``         Roger's look-then-reach behaviour from pluggable pieces (used by lab 7)
``scenes``        the scenes by name and a demonstration controller for each
``draw``, ``notebook``, ``viewer``   matplotlib frames and inline animation, a Jupyter ball placer,
                  the pygame window of ``course sim NAME``

Example
-------
>>> from sim import run
>>> from sim.scenes import build
>>> from sim.controllers import PD
>>> rec = run(build("direct_drive"), PD([1.0], [0.1], [1.0]), seconds=0.5)
>>> rec.actual.shape
(500, 1)
"""
from .recorder import Recorder
from .simulation import Simulation, run
from .scene import Scene, Sensors

__all__ = ["Recorder", "Simulation", "run", "Scene", "Sensors"]
