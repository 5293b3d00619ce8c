"""The pendulum-arm scene obeys J th'' + B th' + mgl sin th = u + tau_d, limits its torque, and runs a PID."""
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from sim import run
from sim.pendulum_arm import PendulumArmScene, PIDController, step_at


def test_free_swing_matches_solve_ivp():
    J, B, mgl = 0.05, 0.02, 0.8
    rec = run(PendulumArmScene(J, B, mgl, angle=1.2), lambda t, s: [0.0], 2.0, dt=5e-4)
    sol = solve_ivp(lambda t, z: [z[1], (-B * z[1] - mgl * math.sin(z[0])) / J], (0, 2.0), [1.2, 0.0],
                    t_eval=rec.time, rtol=1e-10, atol=1e-12)
    assert np.max(np.abs(rec.actual[:, 0] - sol.y[0])) < 4e-3        # semi-implicit Euler: first order in dt


def test_limit_and_disturbance_act():
    scene = PendulumArmScene(0.05, 0.1, 0.0, max_torque=0.5)
    assert scene.actuate([3.0]) == [0.5] and scene.actuate([-3.0]) == [-0.5]
    scene = PendulumArmScene(0.05, 0.1, 0.0)
    rec = run(scene, lambda t, s: [0.0], 0.2, events=step_at(0.1, 1e-3, "push", disturbance=0.2))
    assert rec.actual[99, 0] == 0.0 and rec.actual[-1, 0] > 0.0


def test_default_controller_holds_the_load_at_its_reference():
    scene = PendulumArmScene(mgl=0.5)
    ctrl = scene.default_controller()
    rec = run(scene, ctrl, 4.0)
    assert rec.actual[-1, 0] == pytest.approx(1.0, abs=1e-3)
    assert len(ctrl.log) == 4000 and all(len(row) == 4 for row in ctrl.log)
