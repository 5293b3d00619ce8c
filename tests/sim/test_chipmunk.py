"""The one module that uses pymunk internals: pinned to the tested pymunk, and equal to the public API."""
import numpy as np
import pymunk
import pytest

from sim import chipmunk, run
from sim.controllers import PD
from sim.roger import RogerScene


def test_pymunk_is_the_version_the_direct_calls_were_checked_against():
    # Fails on a pymunk upgrade on purpose: check sim/chipmunk.py against the new version
    # (the private names it lists), then raise TESTED_PYMUNK_VERSION.
    assert pymunk.version == chipmunk.TESTED_PYMUNK_VERSION, (
        f"pymunk {pymunk.version} is installed; sim/chipmunk.py was checked against "
        f"{chipmunk.TESTED_PYMUNK_VERSION}: re-check it, then raise TESTED_PYMUNK_VERSION")
    assert chipmunk.DIRECT


def _episode(direct, monkeypatch):
    monkeypatch.setattr(chipmunk, "DIRECT", direct)
    ball = (0.7, 0.55)
    scene = RogerScene(ball=ball)
    pd = PD([0.08, 0.08, 8, 8, 8, 8], [0.004, 0.004, 1, 1, 1, 1], [0.3, 0.4, 1.2, -1.0, -1.2, 0.3], wrap=True)
    return run(scene, pd, 1.5)


def test_direct_calls_give_what_the_public_api_gives(monkeypatch):
    fast, public = _episode(True, monkeypatch), _episode(False, monkeypatch)
    assert np.array_equal(fast.actual, public.actual) and np.array_equal(fast.torque, public.torque)
    force_fast, force_public = fast.probes["left_contact_force"], public.probes["left_contact_force"]
    assert force_public.max() > 1.0                     # the hand pressed on the ball
    np.testing.assert_allclose(force_fast, force_public, rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("direct", [True, False])
def test_batch_reader_and_writer_match_the_bodies(direct):
    space = pymunk.Space()
    bodies = [pymunk.Body(1.0, 1.0) for _ in range(3)]
    for k, b in enumerate(bodies):
        b.angle, b.angular_velocity = 0.1 * k, -2.0 * k
    space.add(*bodies, pymunk.Body(body_type=pymunk.Body.KINEMATIC))
    assert chipmunk.state_reader(space, bodies, direct)() == [0.0, 0.0, 0.1, -2.0, 0.2, -4.0]
    torques, write = chipmunk.torque_writer(space, bodies, direct)
    torques[0], torques[1], torques[2] = 1.0, 2.0, 3.0
    write()
    assert [b.torque for b in bodies] == [1.0, 2.0, 3.0]
