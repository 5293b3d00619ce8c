"""``course sim NAME``: run one of the simulator's scenes in a window, or headless to files."""
from __future__ import annotations

import pathlib
import sys

HELP = "Run a simulator scene: a pygame window (click to place the ball), or --headless to a CSV log and a plot."


def add_arguments(parser):
    from sim.scenes import SCENES

    parser.add_argument("name", choices=sorted(SCENES), help="the scene")
    parser.add_argument("--headless", action="store_true", help="no window: run, then write a CSV log and plots")
    parser.add_argument("--seconds", type=float, default=None,
                        help="simulated time (s): for --headless (3 s by default), or the window closes after it")
    parser.add_argument("--record", metavar="FILE", default=None,
                        help="write the session's CSV to FILE (a row per 20 ms: time, joint angles, errors, "
                             "phase, arm, ball, estimate)")
    parser.add_argument("--out", default="sim-out", help="directory for the --headless files")
    parser.add_argument("--ball", type=float, nargs=2, metavar=("X", "Y"), default=None,
                        help="ball position in m (Roger; a default one otherwise)")
    parser.add_argument("--control-period", type=int, default=1, help="steps of 1 ms between controller calls")
    parser.add_argument("--latency", type=int, default=0, help="delay of the readings, in control periods")


def _builder(args):
    from sim.scenes import build

    def make():
        scene = build(args.name)
        if args.name == "roger":
            scene.place_ball(*(args.ball or (0.8, 0.5)))
        return scene
    return make


def _record_headless(scene, controller, seconds, path, options):
    """Run as the window would, a log row per 20 ms frame, and write the session CSV."""
    from sim.simulation import Simulation
    from sim.session import SessionLog

    simulation = Simulation(scene, controller, **options)
    log = SessionLog(scene.dof_names)
    frame = max(1, int(round(0.02 / simulation.dt)))
    total = int(round(seconds / simulation.dt))
    while simulation.steps < total:
        simulation.advance(min(frame, total - simulation.steps))
        log.add(scene, controller)
    log.to_csv(path)
    return simulation.recorder


def run(args):
    import matplotlib
    from sim.scenes import default_controller

    if args.record and not pathlib.Path(args.record).resolve().parent.is_dir():
        # checked before the run: a session is not lost at its end for want of a folder
        print(f"course sim: cannot write --record {args.record}: the folder "
              f"{pathlib.Path(args.record).resolve().parent} does not exist", file=sys.stderr)
        return 2
    make = _builder(args)
    options = {"control_period": args.control_period, "latency": args.latency}
    if not args.headless:
        import os
        os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")
        import pygame
        from sim.viewer import run_window
        try:
            run_window(make, default_controller, seconds=args.seconds, record=args.record, **options)
        except pygame.error as exc:          # no screen (a server, a container): say what to do
            print(f"course sim: cannot open a window ({exc}); run with --headless to write files instead")
            return 1
        if args.record:
            print(f"{args.name}: session -> {args.record}")
        return 0
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from sim import run as simulate
    from sim.draw import snapshot

    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    seconds = 3.0 if args.seconds is None else args.seconds
    scene = make()
    controller = default_controller(scene)
    if args.record:
        rec = _record_headless(scene, controller, seconds, args.record, options)
    else:
        rec = simulate(scene, controller, seconds, **options)
    rec.to_csv(out / f"{args.name}.csv")
    fig, axes = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    rec.plot("actual", ax=axes[0], title=f"{args.name}: positions (dashed: references)")
    rec.plot("torque", ax=axes[1], title=f"{args.name}: torques applied")
    fig.tight_layout()
    fig.savefig(out / f"{args.name}.png", dpi=100)
    plt.close(fig)
    snapshot(scene, out / f"{args.name}-final.png")
    print(f"{args.name}: {len(rec)} steps of {seconds} s -> {out / (args.name + '.csv')}, "
          f"{out / (args.name + '.png')}, {out / (args.name + '-final.png')}")
    return 0
