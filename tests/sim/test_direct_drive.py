"""The 1-DOF direct-drive scene under proportional control against python-control's step response."""
import numpy as np
import control as ct
import pytest

from course.models.direct_drive import DirectDriveArm
from course.models.latency import critical_delay
from sim import run
from sim.controllers import PD
from sim.direct_drive import DirectDriveScene


@pytest.mark.parametrize("K, a", [(100.0, 10.0), (1.0, 2.0), (25.0, 3.0)])
def test_proportional_step_matches_closed_loop_transfer_function(K, a):
    model = DirectDriveArm.from_K_a(K, a, J=0.01)
    rec = run(DirectDriveScene(inertia=model.J, damping=model.B), PD([model.A], [0.0], [1.0]), 3.0)
    expected = ct.step_response(model.closed_loop(), timepts=rec.time).outputs
    assert np.max(np.abs(rec.actual[:, 0] - expected)) <= 0.01 * 1.0


@pytest.mark.parametrize("K, a", [(100.0, 10.0), (1.0, 2.0), (25.0, 3.0), (400.0, 10.0)])
def test_torque_acts_in_the_step_it_is_computed_for(K, a):
    """Against the analytic sampled-data loop: the rotor's exact zero-order-hold model, u_k = A (1 - theta_k).

    With the torque a step late (pymunk's raw order) the error was 0.16-0.7 %; the bound is 0.05 %.
    The continuous closed loop differs from this by the hold itself (about 0.24 % for K = 100, a = 10).
    """
    dt = 1e-3
    model = DirectDriveArm.from_K_a(K, a, J=0.01)
    rec = run(DirectDriveScene(inertia=model.J, damping=model.B), PD([model.A], [0.0], [1.0]), 3.0, dt=dt)
    rotor = ct.ss([[0.0, 1.0], [0.0, -model.B / model.J]], [[0.0], [1.0 / model.J]], [[1.0, 0.0]], 0.0)
    plant = ct.sample_system(rotor, dt, "zoh")
    x = np.zeros(2)
    expected = []
    for _ in rec.time:
        expected.append(x[0])
        x = plant.A @ x + plant.B[:, 0] * (model.A * (1.0 - x[0]))
    assert np.max(np.abs(rec.actual[:, 0] - np.array(expected))) <= 0.0005 * 1.0


def _late_error(K, a, seconds, latency):
    model = DirectDriveArm.from_K_a(K, a, J=0.01)
    rec = run(DirectDriveScene(inertia=model.J, damping=model.B), PD([model.A], [0.0], [1.0]),
              seconds, latency=latency)
    tail = rec.error[rec.time > seconds * 0.75, 0]
    return np.max(np.abs(tail))


def test_latency_destabilises_as_the_delay_theory_predicts():
    K, a = 400.0, 10.0
    t_crit, _ = critical_delay(a, K)
    steps = int(t_crit / 1e-3)
    assert steps >= 4
    assert _late_error(K, a, 4.0, latency=steps // 2) < 0.01          # well inside: settles
    assert _late_error(K, a, 4.0, latency=int(1.5 * steps)) > 1.0     # well beyond: grows


def test_torque_limit_and_damping():
    scene = DirectDriveScene(inertia=0.01, damping=0.1, max_torque=0.2)
    rec = run(scene, lambda t, s: [5.0], 1.0)
    assert np.all(rec.torque[:, 0] == 0.2)
    # constant torque against viscous damping: speed tends to tau / B
    assert rec.velocity[-1, 0] == pytest.approx(0.2 / 0.1, rel=1e-3)
