"""The tendon-driven finger scene in its linear range against the fourth-order flexible joint."""
import dataclasses

import numpy as np
import control as ct
import pytest

from course.models.flexible_joint import FlexibleJoint
from course.models.tendon_finger import default_finger
from sim import run
from sim.tendon_finger import TendonFingerScene

PRETENSION = 20.0


def _equivalent_flexible_joint(finger):
    """Antagonistic pair, motors moving in opposition: one motor of twice the inertia and friction."""
    k = float(finger.joint_stiffness(PRETENSION)[0, 0])
    return FlexibleJoint(m=finger.link_inertia[0, 0], b=2 * finger.motor_inertia[0], k=k,
                         d_q=finger.link_viscous[0], d_theta=2 * finger.motor_viscous[0])


def test_linear_range_matches_flexible_joint_model():
    finger = dataclasses.replace(default_finger(), motor_coulomb=np.zeros(2))   # linear: no Coulomb term
    r = finger.pulley[0]
    scene = TendonFingerScene(finger=finger, pretension=PRETENSION)
    theta0 = [b.angle for b in scene.bodies[:2]]

    def u(t):
        return 2e-3 if t < 0.05 else -1e-3 if t < 0.1 else 0.0
    hold = r * PRETENSION           # each motor holds its tendon's pretension
    rec = run(scene, lambda t, s: [hold + u(t) / 2, hold - u(t) / 2, 0.0], 0.3)
    # the scene holds each command for a step, so compare with the zero-order-hold discretisation
    plant = ct.sample_system(_equivalent_flexible_joint(finger).state_space(), 1e-3, "zoh")
    x = ct.forced_response(plant, timepts=rec.time, inputs=[u(t) for t in rec.time]).states
    q_sim = rec.actual[:, 2]
    theta_sim = ((rec.actual[:, 0] - theta0[0]) - (rec.actual[:, 1] - theta0[1])) / 2
    assert np.max(np.abs(q_sim - x[0])) <= 1e-3 * np.max(np.abs(x[0]))
    assert np.max(np.abs(theta_sim - x[2])) <= 1e-3 * np.max(np.abs(x[2]))


def test_tendon_force_reading_follows_the_force_law_and_pretension():
    finger = default_finger()
    for pretension in (5.0, 20.0, 40.0):
        scene = TendonFingerScene(pretension=pretension)
        assert scene.sense(0.0).tendon_force == pytest.approx((pretension, pretension))
    # wind motor 1 up: its tendon tightens along the exponential law, the joint turns toward it
    scene = TendonFingerScene()
    rec = run(scene, lambda t, s: [0.2, 0.1, 0.0], 0.2)
    (t1, t2, q), _ = scene.read()
    assert scene.force == pytest.approx(list(finger.tendon_force((t1, t2), (q,))))
    assert rec.probes["tendon_force_1"][-1] > PRETENSION


def test_coulomb_friction_holds_the_motors_below_breakaway():
    finger = default_finger()
    hold = finger.pulley[0] * PRETENSION
    nudge = 0.5 * finger.motor_coulomb[0]         # well below the Coulomb level
    rec = run(TendonFingerScene(), lambda t, s: [hold + nudge, hold - nudge, 0.0], 0.5)
    free = run(TendonFingerScene(finger=dataclasses.replace(finger, motor_coulomb=np.zeros(2))),
               lambda t, s: [hold + nudge, hold - nudge, 0.0], 0.5)
    moved = abs(rec.actual[-1, 2] - rec.actual[0, 2])
    assert moved < 0.1 * abs(free.actual[-1, 2] - free.actual[0, 2])
