"""Scene: a permanent-magnet DC motor driving a load through a gearbox, commanded in volts.

The armature current obeys ``L dI/dt = V - R I - Kb w_m`` and is integrated exactly over
each substep with the rotor speed held; the rotor gets ``Kt I - B_m w_m``, the load
``-B_L w_L``, and a pymunk gear joint ties them (``w_L = eta w_m``). The supply limit on
the voltage bounds the torque by the motor's torque-speed line.
"""
from __future__ import annotations

import math

import pymunk

from course.models.dc_motor import DCMotor

from .controllers import PD
from .scene import Scene, Sensors

__all__ = ["DCMotorGearScene", "DEFAULT_MOTOR"]

#: A small hobby-servo motor (the kit's example values, not from the sources).
DEFAULT_MOTOR = DCMotor(R=2.0, L=1e-3, Kt=0.05, J=1e-5, B=1e-6)


class DCMotorGearScene(Scene):
    """DC motor, gear reduction ``eta`` (< 1) and a load; one DOF, the load angle.

    The controller's command is the armature voltage (V). The recorder's torque column
    is the motor torque ``Kt I`` (N m); the probes are the motor angle and speed, the
    current and the voltage applied.

    Parameters
    ----------
    motor : course.models.dc_motor.DCMotor, optional
        The motor (its ``J`` and ``B`` are the rotor's own).
    eta : float, optional
        Gear reduction, load speed over motor speed.
    load_inertia, load_damping : float, optional
        ``J_L`` (kg m^2) and ``B_L`` (N m s/rad) on the output shaft.
    supply : float, optional
        Largest voltage magnitude the driver can apply, V.
    substeps : int, optional
        Substeps per simulation step (the electrical time constant is short).

    Examples
    --------
    >>> scene = DCMotorGearScene()
    >>> scene.actuate([6.0]); scene.step(0.001)
    [0.0]
    >>> scene.current > 0
    True
    """

    name = "dc_motor"
    dof_names = ("load",)
    dof_units = ("rad",)
    probe_names = ("motor_angle", "motor_speed", "current", "voltage")
    probe_units = ("rad", "rad/s", "A", "V")
    bounds = (-0.4, 0.4, -0.4, 0.4)

    def __init__(self, motor=DEFAULT_MOTOR, eta=0.05, load_inertia=2e-3, load_damping=1e-4,
                 supply=12.0, substeps=2):
        super().__init__()
        if not 0 < eta <= 1:
            raise ValueError(f"eta is the speed reduction and must lie in (0, 1], got {eta}")
        self.motor, self.eta, self.supply, self.substeps = motor, eta, supply, substeps
        self.load_damping = load_damping
        self.rotor = pymunk.Body(1.0, motor.J)
        self.rotor.position = (-0.2, 0.0)
        self.load = pymunk.Body(1.0, load_inertia)
        self.load.position = (0.1, 0.0)
        marks = [pymunk.Segment(self.rotor, (0, 0), (0.05, 0), 0.01),
                 pymunk.Segment(self.load, (0, 0), (0.25, 0), 0.02)]
        for m, c in zip(marks, ("darkorange", "steelblue")):
            m.sensor, m.colour = True, c
        static = self.space.static_body
        self.space.add(self.rotor, self.load, *marks,
                       pymunk.PivotJoint(static, self.rotor, self.rotor.position),
                       pymunk.PivotJoint(static, self.load, self.load.position),
                       pymunk.GearJoint(self.rotor, self.load, 0.0, 1.0 / eta))   # w_rotor = w_load / eta
        self.current = 0.0
        self.voltage = 0.0

    def default_controller(self):
        """Return a PD law in volts that turns the load to 1 rad.

        Returns
        -------
        sim.controllers.PD
            200 V/rad and 5 V s/rad on the load angle.

        Examples
        --------
        >>> DCMotorGearScene().default_controller().kp
        [200.0]
        """
        return PD([200.0], [5.0], [1.0])

    def read(self):
        w = self.load.angular_velocity
        return [self.load.angle + self.lead * w], [w]

    def sense(self, t):
        q, qd = self.read()
        w = self.rotor.angular_velocity
        return Sensors(t, q, qd, current=self.current, motor_angle=self.rotor.angle + self.lead * w,
                       motor_speed=w)

    def probe(self):
        w = self.rotor.angular_velocity
        return (self.rotor.angle + self.lead * w, w, self.current, self.voltage)

    def actuate(self, torques, qd=None):
        self.voltage = min(self.supply, max(-self.supply, float(torques[0])))
        return [self.motor.Kt * self.current]

    def step(self, dt):
        if dt != self.dt:
            self.set_step(dt)
        m, h = self.motor, dt / self.substeps
        decay = math.exp(-m.R * h / m.L) if m.L > 0 else 0.0
        for _ in range(self.substeps):
            w = self.rotor.angular_velocity
            steady = (self.voltage - m.Kb * w) / m.R          # current the loop settles to at this speed
            self.current = steady + (self.current - steady) * decay
            self.rotor.torque = m.Kt * self.current - m.B * w
            self.load.torque = -self.load_damping * self.load.angular_velocity
            self.space.step(h)
        self.time += dt
