"""Roger's scene: eye images against ray casting in pymunk, touch, motor limits, reproducibility."""
import math

import numpy as np
import pymunk
import pytest

from course.models import roger as R
from sim import run
from sim.controllers import PD
from sim.roger import RogerScene


def _ray_cast_image(scene, eye_index):
    """Label each pixel by the first shape its centre ray meets, found by pymunk's segment query."""
    eye = R.eye_position(("left", "right")[eye_index])
    theta = scene.read()[0][eye_index]
    labels = {}
    for shape in scene.space.shapes:
        if isinstance(shape, pymunk.Circle) and not shape.sensor:
            labels[shape] = R.BALL if shape.body is scene.ball_body else R.HAND
    mask = pymunk.ShapeFilter()
    image = np.zeros(R.NPIXELS, dtype=np.int8)
    for i in range(R.NPIXELS):
        ang = theta + math.atan2(i + 0.5 - R.FOCAL_LENGTH, R.FOCAL_LENGTH)
        end = (eye[0] + 10 * math.cos(ang), eye[1] + 10 * math.sin(ang))
        hits = [h for h in scene.space.segment_query(eye, end, 0.0, mask) if h.shape in labels]
        if hits:
            image[i] = labels[min(hits, key=lambda h: h.alpha).shape]
    return image


@pytest.mark.parametrize("ball, q", [
    ((0.9, 0.3), R.HOME),
    ((1.2, -0.7), (0.2, -0.4, 1.2, -0.6, -1.0, 0.9)),
    ((0.5, 0.9), (0.9, 0.7, 0.4, 0.8, -0.2, 0.3)),       # a hand in front of the ball
    ((-1.0, 1.5), R.HOME),                                 # behind: nothing seen
])
def test_eye_images_match_ray_casting(ball, q):
    scene = RogerScene(q0=q, ball=ball)
    scene.space.step(1e-9)            # let pymunk index the shapes where they now are
    s = scene.sense(0.0)
    for k in range(2):
        np.testing.assert_array_equal(s.images[k], _ray_cast_image(scene, k))


def test_foveated_ball_fills_the_pinhole_width():
    ball = (1.1, 0.4)
    eye = R.eye_position("left")
    theta = math.atan2(ball[1] - eye[1], ball[0] - eye[0])
    scene = RogerScene(q0=(theta, 0.0) + R.HOME[2:], ball=ball)
    img = scene.sense(0.0).images[0]
    alpha = math.asin(R.R_BALL / math.dist(ball, eye))
    width = 2 * R.FOCAL_LENGTH * math.tan(alpha)          # the pinhole formula, centred ball
    assert abs((img == R.BALL).sum() - width) <= 1.0
    assert abs(R.image_angle_error(img)) < 1e-12


class ReachAndLog(PD):
    def __init__(self, ball, side):
        qref = list(R.HOME)
        i = 2 if side == "left" else 4
        qref[i:i + 2] = R.reach_angles(*ball, side)
        super().__init__([0.0, 0.0, 8, 8, 8, 8], [0.0, 0.0, 1, 1, 1, 1], qref, wrap=True)
        self.log = []

    def __call__(self, t, s):
        self.log.append((s.contact, s.contact_force, R.hand_positions(s.q)))
        return super().__call__(t, s)


@pytest.mark.parametrize("ball, side", [((0.7, 0.55), "left"), ((0.6, -0.7), "right")])
def test_contact_reported_exactly_while_a_hand_touches_the_ball(ball, side):
    ctrl = ReachAndLog(ball, side)
    run(RogerScene(ball=ball), ctrl, 2.5)
    k = 0 if side == "left" else 1
    touching_seen = False
    # pymunk finds contacts at the start of a step, so a reading may lag the geometry by one
    # step: allow the hand's travel in one step (under 3 mm here) either way.
    lag = 3e-3
    for contact, force, hands in ctrl.log:
        gaps = [math.dist(h, ball) - (R.R_BALL + R.R_TACTILE) for h in hands]
        assert not contact[1 - k] and gaps[1 - k] > 0.01
        if contact[k]:
            touching_seen = True
            assert gaps[k] <= lag
        else:
            assert gaps[k] >= -lag and force[k] == 0.0
    assert touching_seen and ctrl.log[-1][0][k] and ctrl.log[-1][1][k] > 0.0


def test_no_contact_without_a_ball_and_ball_placement_is_checked():
    ctrl = ReachAndLog((0.7, 0.55), "left")
    run(RogerScene(), ctrl, 1.0)
    assert not any(c[0][0] or c[0][1] for c in ctrl.log)
    scene = RogerScene()
    with pytest.raises(ValueError, match="outside the world"):
        scene.place_ball(2.5, 0.0)
    with pytest.raises(ValueError, match="overlaps"):
        scene.place_ball(0.1, 0.1)


def test_motor_torques_are_clipped_to_the_torque_speed_lines():
    rec = run(RogerScene(), lambda t, s: [50.0, -50.0, 1e4, -1e4, 1e4, 1e4], 0.3)
    for j in range(6):
        tau, w = rec.torque[:, j], rec.velocity[:, j]
        for v, om in zip(tau, w):
            assert abs(v) <= R.STALL_TORQUE[j] + 1e-12
            if v * om > 0:
                assert abs(v) <= R.STALL_TORQUE[j] * (1 - abs(om) / R.NO_LOAD_SPEED[j]) + 1e-9
    # the eyes stop at their limits, give or take one step at the motor's no-load speed
    assert np.all(np.abs(rec.actual[:, :2]) <= R.EYE_LIMIT + R.NO_LOAD_SPEED[0] * 1e-3)
    assert np.all(np.abs(np.abs(rec.actual[-1, :2]) - R.EYE_LIMIT) < 0.02)


def test_roger_runs_are_bit_identical():
    def once():
        ball = (0.7, 0.55)
        return run(RogerScene(ball=ball), ReachAndLog(ball, "left"), 1.0)
    a, b = once(), once()
    assert np.array_equal(a.actual, b.actual) and np.array_equal(a.torque, b.torque)
    assert np.array_equal(a.probes["left_contact_force"], b.probes["left_contact_force"])


_EPISODE = """
import hashlib
from sim import run
from sim.reach import LookAndReach
from sim.roger import RogerScene
rec = run(RogerScene(ball=(0.75, -0.4)), LookAndReach(), 0.6, control_period=5)
print(hashlib.sha256(rec.actual.tobytes() + rec.torque.tobytes()).hexdigest())
"""


def test_roger_runs_are_bit_identical_across_processes():
    import subprocess
    import sys
    here = {}
    exec(_EPISODE.replace("print(", "here['digest'] = ("), {"here": here})
    out = subprocess.run([sys.executable, "-c", _EPISODE], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == here["digest"]
