"""The pymunk two-link arm (and Roger's arms) against the Lagrangian model integrated by scipy."""
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from course.models import roger as R
from course.models.two_link_arm import forward_dynamics, forward_kinematics
from sim import run
from sim.controllers import PD
from sim.roger import RogerScene
from sim.two_link_arm import TwoLinkArmScene

KP, KD = np.array([4.0, 2.0]), np.array([0.4, 0.15])


def _lagrangian(model, q0, ref, seconds, dt):
    def f(t, x):
        tau = KP * (ref - x[:2]) - KD * x[2:]
        return np.r_[x[2:], forward_dynamics(model, x[:2], x[2:], tau)]
    t = np.arange(int(round(seconds / dt))) * dt
    sol = solve_ivp(f, (0, t[-1]), np.r_[q0, 0.0, 0.0], method="RK45", t_eval=t, rtol=1e-10, atol=1e-12)
    return sol.y[:2].T


def test_two_link_scene_matches_lagrangian_model():
    q0, ref = np.array([0.2, 0.3]), np.array([1.2, -0.9])
    scene = TwoLinkArmScene(q0=q0)
    rec = run(scene, PD(KP, KD, ref), 2.0)
    expected = _lagrangian(scene.model, q0, ref, 2.0, 1e-3)
    err = np.max(np.abs(rec.actual - expected))
    assert err < 0.01 * np.max(np.abs(ref - q0))      # within 1 % of the largest step


@pytest.mark.parametrize("side", ["left", "right"])
def test_roger_arm_matches_lagrangian_model(side):
    i = 2 if side == "left" else 4
    q0 = np.array(R.HOME)
    ref = q0.copy()
    ref[i:i + 2] += (-0.8, 1.0) if side == "left" else (0.8, -1.0)
    kp, kd = np.zeros(6), np.zeros(6)
    kp[i:i + 2], kd[i:i + 2] = KP, KD
    scene = RogerScene(torque_limits=False)
    rec = run(scene, PD(kp, kd, ref), 2.0)
    expected = _lagrangian(scene.model, q0[i:i + 2], ref[i:i + 2], 2.0, 1e-3)
    err = np.max(np.abs(rec.actual[:, i:i + 2] - expected))
    assert err < 0.01
    # the elbow pivot stays together: the hand is where forward kinematics of the bodies' angles puts it
    upper, fore = scene.links[i - 2], scene.links[i - 1]
    hand = fore.local_to_world((R.L_ARM2, 0.0))
    sx, sy = R.shoulder_position(side)
    body_q = (upper.angle, fore.angle - upper.angle)
    assert math.dist(hand, forward_kinematics(R.ARM, body_q) + (sx, sy)) < 1e-4
