"""The runner's control period, latency, zero-order hold, events, determinism; the recorder's outputs."""
import numpy as np
import pytest

from sim import run, Recorder
from sim.direct_drive import DirectDriveScene


class Probe:
    def __init__(self):
        self.calls = []
        self.reference = [0.5]

    def __call__(self, t, s):
        self.calls.append((t, s.t))
        return [len(self.calls) * 0.01]


@pytest.mark.parametrize("period, latency", [(1, 0), (5, 0), (5, 2), (3, 4)])
def test_controller_called_every_period_with_delayed_readings(period, latency):
    probe = Probe()
    rec = run(DirectDriveScene(), probe, 0.06, control_period=period, latency=latency)
    times = np.array([c[0] for c in probe.calls])
    seen = np.array([c[1] for c in probe.calls])
    np.testing.assert_allclose(np.diff(times), period * 1e-3)
    expected = np.maximum(times - latency * period * 1e-3, 0.0)
    np.testing.assert_allclose(seen, expected, atol=1e-12)
    # zero-order hold: the torque changes only at control instants
    changes = np.flatnonzero(np.diff(rec.torque[:, 0]) != 0) + 1
    assert np.all(changes % period == 0)
    assert np.all(rec.reference[:, 0] == 0.5)


def test_bad_settings_are_refused():
    with pytest.raises(ValueError, match="control_period"):
        run(DirectDriveScene(), lambda t, s: [0.0], 0.01, control_period=0)
    with pytest.raises(ValueError, match="latency"):
        run(DirectDriveScene(), lambda t, s: [0.0], 0.01, latency=-1)


def test_events_run_before_their_step_and_are_marked():
    def kick(scene):
        scene.rotor.angular_velocity = 1.0
    rec = run(DirectDriveScene(damping=0.0), lambda t, s: [0.0], 0.02, events={10: kick})
    assert rec.velocity[9, 0] == 0.0 and rec.velocity[10, 0] == 1.0
    assert rec.events == [(pytest.approx(0.01), "kick")]


def test_repeated_runs_are_bit_identical():
    def once():
        return run(DirectDriveScene(), lambda t, s: [0.3 * np.sin(40 * t) - 0.2 * s.q[0]], 0.5)
    a, b = once(), once()
    assert np.array_equal(a.actual, b.actual) and np.array_equal(a.torque, b.torque)


def test_recorder_csv_and_plot(tmp_path):
    rec = run(DirectDriveScene(), Probe(), 0.01)
    path = tmp_path / "log.csv"
    rec.to_csv(path)
    lines = path.read_text().splitlines()
    assert lines[0] == "time_s,theta_reference_rad,theta_actual_rad,theta_error_rad,theta_torque_N m"
    assert len(lines) == 11
    ax = rec.plot("actual")
    assert ax.get_xlabel() == "time [s]" and ax.get_ylabel() == "position [rad]" and ax.get_title()
    assert rec.plot("torque").get_ylabel() == "torque [N m]"
    with pytest.raises(KeyError, match="no DOF"):
        rec.column("elbow")
    assert isinstance(rec, Recorder)
