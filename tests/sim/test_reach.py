"""Roger's look-then-reach controller built from the course's pieces, and with a broken piece."""
import math

import numpy as np
import pytest

from course.models import roger as R
from sim import run
from sim.reach import LookAndReach, pd_torque
from sim.roger import RogerScene


@pytest.mark.parametrize("ball", [(0.8, 0.5), (0.6, -0.45), (0.95, 0.15)])
def test_foveates_triangulates_and_touches(ball):
    ctrl = LookAndReach()
    scene = RogerScene(ball=ball)
    rec = run(scene, ctrl, 2.0, control_period=5)
    assert ctrl.phase == "touch" and ctrl.arm == R.choose_arm(*ball)
    assert math.dist(ctrl.estimate, ball) < 0.02          # quantised pixels: about a centimetre
    assert ctrl.reach_time < ctrl.contact_time < 2.0
    k = 2 if ctrl.arm == "left" else 4
    t_touch = rec.time >= ctrl.contact_time
    assert np.all(rec.probes[f"{ctrl.arm}_contact_force"][~t_touch][:int(ctrl.reach_time * 1000)] == 0.0)
    assert rec.reference[-1, k] == pytest.approx(R.reach_angles(*ctrl.estimate, ctrl.arm)[0])


def test_look_only_centres_the_ball_in_both_images():
    scene = RogerScene(ball=(0.7, -0.3))
    ctrl = LookAndReach(reach=False)
    run(scene, ctrl, 1.0, control_period=5)
    for image in scene.sense(0.0).images:
        assert abs(R.ball_pixel_centre(image) - 64.0) <= 1.0
    assert ctrl.phase == "look" and ctrl.arm is None


def test_a_wrong_damper_sign_makes_the_eyes_run_away():
    def bad_pd(kp, kd, ref, q, qd):
        return kp * (ref - q) + kd * qd
    scene = RogerScene(ball=(0.7, 0.3))
    ctrl = LookAndReach(pieces={"pd_torque": bad_pd}, reach=True)
    run(scene, ctrl, 1.0, control_period=5)
    assert ctrl.phase == "look"


def test_pd_torque_scalar_and_array():
    assert pd_torque(2.0, 0.5, 1.0, 0.25, 1.0) == 1.0
    np.testing.assert_allclose(pd_torque(np.ones(3), 0.5, np.zeros(3), np.ones(3), np.ones(3)), [-1.5] * 3)
