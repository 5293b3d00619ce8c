"""Scenes describe themselves: a scene defined here is found by name, runs, and shows in the command line."""
import numpy as np
import pymunk
import pytest

from course.cli import main
from sim import run
from sim.controllers import PD
from sim.scene import REGISTRY, Scene
from sim.scenes import SCENES, build, default_controller


@pytest.fixture
def spinner_scene():
    class Spinner(Scene):
        """A free rotor: the smallest scene, written only here."""
        name = "test_spinner"
        dof_names = ("angle",)
        dof_units = ("rad",)

        def __init__(self):
            super().__init__()
            self.rotor = pymunk.Body(1.0, 0.1)
            self.space.add(self.rotor, pymunk.PivotJoint(self.space.static_body, self.rotor, (0, 0)))
            self.decor.append(pymunk.Segment(self.rotor, (0, 0), (0.5, 0), 0.02))

        def default_controller(self):
            return PD([1.0], [0.5], [0.7])

        def read(self):
            w = self.rotor.angular_velocity
            return [self.rotor.angle + self.lead * w], [w]

        def actuate(self, torques, qd=None):
            self.rotor.torque = float(torques[0])
            return [float(torques[0])]
    yield Spinner
    REGISTRY.pop("test_spinner", None)


def test_a_scene_class_is_all_it_takes(spinner_scene, tmp_path):
    assert SCENES["test_spinner"] is spinner_scene
    scene = build("test_spinner")
    rec = run(scene, default_controller(scene), 20.0)
    assert abs(rec.actual[-1, 0] - 0.7) < 1e-3
    assert main(["sim", "test_spinner", "--headless", "--seconds", "0.1", "--out", str(tmp_path)]) == 0
    assert (tmp_path / "test_spinner.csv").exists()


def test_the_kit_scenes_carry_controllers_and_targets():
    assert {"direct_drive", "dc_motor", "tendon_finger", "two_link_arm", "roger"} <= set(SCENES)
    for name in SCENES:
        scene = build(name)
        assert callable(default_controller(scene))
        if scene.target is None:
            with pytest.raises(ValueError, match="nothing to place"):
                scene.place_target(0.1, 0.1)
    roger = build("roger")
    roger.place_target(*roger.default_target)
    assert roger.ball == roger.default_target and not hasattr(Scene, "place_ball")
    with pytest.raises(KeyError, match="no scene named"):
        build("nonsense")
