"""Simulator speed: steps per second of each scene under a Python PD law at 1 kHz, against raw pymunk.

For every scene three loops run the same space for the same number of 1 ms steps:

* ``sim``: :func:`sim.run` with a :class:`sim.controllers.PD` on every actuated DOF (recorder on);
* ``raw+PD``: a hand-written pymunk loop doing the same PD through pymunk's properties (for the
  scenes whose physics is pymunk alone; the motor's electrical loop and the finger's tendons are
  Python code of the scene, so they have no "raw" equivalent);
* ``raw``: ``space.step`` alone (with the scene's substeps), no control at all.

The last two lines are the Roger figures: the real-time factor of ``sim`` with PD on all six
DOF (target >= 80) and its cost relative to the hand-written ``raw+PD`` loop (target <= 3).

Times are CPU seconds of this process (best of a few repeats), so a busy machine distorts them
less than wall-clock times would. Run: ``MPLBACKEND=Agg .venv/bin/python benchmarks/sim.py [--seconds S]``.
"""
from __future__ import annotations

import argparse
import os
import sys
import time

# This file is called sim.py: keep its folder off the path so that ``import sim`` finds the package.
sys.path[:] = [p for p in sys.path if os.path.abspath(p or ".") != os.path.dirname(os.path.abspath(__file__))]

from course.models import roger as R
from sim import run
from sim.controllers import PD
from sim.scenes import build


def best_of(repeats, fn):
    times = []
    for _ in range(repeats):
        t0 = time.process_time()          # CPU time: other processes on the machine do not count
        fn()
        times.append(time.process_time() - t0)
    return min(times)


def _pd_for(name, scene):
    if name == "roger":
        ref = list(R.reach_angles(0.8, 0.5, "left"))
        return PD([0.08, 0.08, 40, 40, 40, 40], [0.004, 0.004, 4, 4, 4, 4],
                  [0.4, 0.5, ref[0], ref[1], -1.2, 0.3])
    if name == "tendon_finger":
        hold = scene.finger.pulley[0] * scene.force[0]
        return lambda t, s: [hold + 0.2 * (0.3 - s.q[2]) - 0.03 * s.qd[0], hold - 0.2 * (0.3 - s.q[2]) + 0.03 * s.qd[1], 0.0]
    n = len(scene.dof_names)
    return PD([2.0] * n, [0.2] * n, [0.5] * n)


def _bodies_and_torque_map(name, scene):
    """Bodies whose angles make the DOFs, and how joint torques become body torques (for raw+PD)."""
    if name == "roger":
        return scene.eyes + scene.links
    if name == "two_link_arm":
        return [scene.link1, scene.link2]
    if name == "direct_drive":
        return [scene.rotor]
    return None


def raw_pd_loop(name, steps):
    """The hand-written pymunk loop: read angles through pymunk, PD, set torques, step."""
    scene = build(name, **({"ball": (0.8, 0.5)} if name == "roger" else {}))
    bodies = _bodies_and_torque_map(name, scene)
    space, dt = scene.space, 1e-3
    if name == "roger":
        e1, e2, a, b, c, d = bodies
        kp, kd = (0.08, 0.08, 40, 40, 40, 40), (0.004, 0.004, 4, 4, 4, 4)
        ref = list(R.reach_angles(0.8, 0.5, "left"))
        ref = (0.4, 0.5, ref[0], ref[1], -1.2, 0.3)

        def body():
            for _ in range(steps):
                qa, qc = a.angle, c.angle
                wa, wc = a.angular_velocity, c.angular_velocity
                q = (e1.angle, e2.angle, qa, b.angle - qa, qc, d.angle - qc)
                w = (e1.angular_velocity, e2.angular_velocity, wa, b.angular_velocity - wa, wc,
                     d.angular_velocity - wc)
                tau = [p * (r - x) - v * y for p, v, r, x, y in zip(kp, kd, ref, q, w)]
                e1.torque, e2.torque = tau[0], tau[1]
                a.torque, b.torque = tau[2] - tau[3], tau[3]
                c.torque, d.torque = tau[4] - tau[5], tau[5]
                space.step(dt)
        return body
    if name == "two_link_arm":
        l1, l2 = bodies

        def body():
            for _ in range(steps):
                q1, q2 = l1.angle, l2.angle - l1.angle
                w1, w2 = l1.angular_velocity, l2.angular_velocity - l1.angular_velocity
                t1, t2 = 2.0 * (0.5 - q1) - 0.2 * w1, 2.0 * (0.5 - q2) - 0.2 * w2
                l1.torque, l2.torque = t1 - t2, t2
                space.step(dt)
        return body
    if name == "direct_drive":
        rotor, B = bodies[0], scene.damping

        def body():
            for _ in range(steps):
                w = rotor.angular_velocity
                rotor.torque = 2.0 * (0.5 - rotor.angle) - 0.2 * w - B * w
                space.step(dt)
        return body
    return None


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=5.0, help="simulated seconds per measurement")
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args(argv)
    steps = int(args.seconds * 1000)
    print(f"{'scene':15s} {'sim+PD steps/s':>15s} {'raw+PD steps/s':>15s} {'raw steps/s':>13s} "
          f"{'realtime x':>11s} {'sim/raw+PD':>11s}")
    results = {}
    for name in ("direct_drive", "dc_motor", "tendon_finger", "two_link_arm", "roger"):
        kwargs = {"ball": (0.8, 0.5)} if name == "roger" else {}
        holder = {}

        def with_sim():
            scene = build(name, **kwargs)
            holder["rec"] = run(scene, _pd_for(name, scene), args.seconds)
        t_sim = best_of(args.repeats, with_sim)

        def raw_only():
            scene = build(name, **kwargs)
            space, n, h = scene.space, scene.substeps, 1e-3 / scene.substeps
            for _ in range(steps * n):
                space.step(h)
        t_raw = best_of(args.repeats, raw_only)
        loop = raw_pd_loop(name, steps)
        t_raw_pd = best_of(args.repeats, loop) if loop else float("nan")
        results[name] = (t_sim, t_raw_pd, t_raw)
        raw_pd = f"{steps / t_raw_pd:15.0f}" if loop else f"{'n/a':>15s}"
        ratio = f"{t_sim / t_raw_pd:11.2f}" if loop else f"{'n/a':>11s}"
        print(f"{name:15s} {steps / t_sim:15.0f} {raw_pd} {steps / t_raw:13.0f} {args.seconds / t_sim:11.1f} {ratio}")
    t_sim, t_raw_pd, t_raw = results["roger"]
    print(f"roger_overhead_vs_step_only: {t_sim / t_raw:.2f}")
    print(f"roger_realtime_factor: {args.seconds / t_sim:.1f}")
    print(f"roger_overhead_vs_raw: {t_sim / t_raw_pd:.2f}")


if __name__ == "__main__":
    main()
