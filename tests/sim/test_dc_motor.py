"""The motor-and-gearbox scene against the motor transfer function with the reflected load."""
import numpy as np
import control as ct
import pytest

from course.models.dc_motor import DCMotor
from course.models.gearbox import reflected_damping, reflected_inertia
from sim import run
from sim.dc_motor import DCMotorGearScene, DEFAULT_MOTOR


@pytest.mark.parametrize("eta, J_L, B_L", [(0.05, 2e-3, 1e-4), (0.2, 5e-4, 0.0), (1.0, 1e-5, 1e-6)])
def test_voltage_step_matches_motor_transfer_function_with_reflected_load(eta, J_L, B_L):
    m = DEFAULT_MOTOR
    rec = run(DCMotorGearScene(eta=eta, load_inertia=J_L, load_damping=B_L), lambda t, s: [3.0], 0.3)
    seen = DCMotor(R=m.R, L=m.L, Kt=m.Kt, J=reflected_inertia(m.J, J_L, eta), B=reflected_damping(m.B, B_L, eta))
    expected = ct.forced_response(seen.position_tf(), timepts=rec.time, inputs=np.full(len(rec.time), 3.0)).outputs
    motor_angle = rec.probes["motor_angle"]
    assert np.max(np.abs(motor_angle - expected)) <= 1e-3 * np.max(np.abs(expected))
    np.testing.assert_allclose(rec.actual[:, 0], eta * motor_angle, atol=1e-9)     # the gear holds


def test_reflected_inertia_is_what_the_motor_feels():
    """Without the load the same torque spins the rotor faster: compare the accelerations."""
    m = DEFAULT_MOTOR
    torque_source = DCMotor(R=m.R, L=0.0, Kt=m.Kt, J=m.J, B=0.0, Kb=1e-12)   # no back-emf: constant torque

    def accel(J_L):
        rec = run(DCMotorGearScene(motor=torque_source, eta=0.1, load_inertia=J_L, load_damping=0.0),
                  lambda t, s: [1.0], 0.002)
        return rec.probes["motor_speed"][1] / 1e-3
    assert accel(1e-12) / accel(1e-3) == pytest.approx(reflected_inertia(m.J, 1e-3, 0.1) / m.J, rel=1e-3)


@pytest.mark.parametrize("inductance", [0.0, DEFAULT_MOTOR.L])
def test_supply_limit_bounds_torque_by_the_torque_speed_line(inductance):
    m = DCMotor(R=DEFAULT_MOTOR.R, L=inductance, Kt=DEFAULT_MOTOR.Kt, J=DEFAULT_MOTOR.J, B=DEFAULT_MOTOR.B)
    rec = run(DCMotorGearScene(motor=m, supply=12.0), lambda t, s: [100.0], 1.0)
    assert np.all(rec.probes["voltage"] == 12.0)
    w = rec.probes["motor_speed"]
    shaft = rec.torque[:, 0] - m.B * w          # the line gives the shaft torque, net of rotor friction
    line = np.array([m.torque_speed_line(12.0, x) for x in w])
    if inductance == 0.0:
        # each torque was set at a speed no higher than the one read at the step before
        assert np.all(shaft[1:] <= line[:-1] + 1e-12)
    # (with inductance the current lags and may sit above the steady-state line while accelerating)
    assert shaft[-1] == pytest.approx(line[-1], rel=1e-3)
