"""What every viewer shows of a scene (sim.bench) and the session log (sim.session)."""
import csv
import math

import numpy as np
import pytest

from course.models import roger as R
from sim import Simulation
from sim.bench import bench_state, wrapped_errors
from sim.roger import RogerScene
from sim.scenes import build, default_controller
from sim.session import SessionLog


def test_roger_state_follows_the_controller_through_look_reach_touch():
    scene = RogerScene(ball=(0.8, 0.5))
    controller = scene.default_controller()
    simulation = Simulation(scene, controller, control_period=5)
    phases = []
    while scene.time < 1.0 and controller.phase != "touch":
        simulation.advance(20)
        state = bench_state(scene, controller)
        phases.append(state.phase)
    assert phases[0] == "look" and "reach" in phases and phases[-1] == "touch"
    assert state.arm == "left" and state.ball == (0.8, 0.5)
    assert state.estimate == controller.estimate and state.estimate_error < 0.02
    assert state.contact_force[0] > 0.0 and state.contact_force[1] == 0.0
    assert state.gains == controller.gains
    # the eye images are those the controller's reading would have now: ball centred in both
    for image in state.images:
        ball = np.flatnonzero(image == R.BALL)
        assert abs(ball.mean() + 0.5 - R.NPIXELS / 2) < 2
    q = scene.read()[0]
    expected = [(r - x + math.pi) % (2 * math.pi) - math.pi for r, x in zip(controller.reference, q)]
    assert state.errors == pytest.approx(expected)


def test_a_scene_without_eyes_or_ball_has_none_of_them():
    scene = build("direct_drive")
    state = bench_state(scene, default_controller(scene))
    assert state.images is None and state.ball is None and state.phase is None and state.estimate_error is None
    assert state.errors is not None and len(state.errors) == 1


def test_wrapped_errors_wrap_angles_only():
    assert wrapped_errors([math.pi + 0.1], [0.0], ("rad",))[0] == pytest.approx(-math.pi + 0.1)
    assert wrapped_errors([5.0], [0.0], ("m",)) == (5.0,)


def test_session_log_runs_and_events(tmp_path):
    scene = RogerScene(ball=(0.8, 0.5))
    controller = scene.default_controller()
    log = SessionLog(scene.dof_names)
    log.add(scene, controller)
    log.new_run()
    log.add(scene, controller, "ball placed")
    assert log.to_csv(tmp_path / "s.csv") == 2
    rows = list(csv.DictReader(open(tmp_path / "s.csv")))
    assert [r["run"] for r in rows] == ["0", "1"] and rows[1]["event"] == "ball placed"
    assert float(rows[0]["left_shoulder_rad"]) == pytest.approx(R.HOME[2], abs=1e-6)
