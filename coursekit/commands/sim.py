"""``course sim NAME``: run one of the simulator's scenes in a window, or headless to files."""
from __future__ import annotations

import pathlib

HELP = "Run a simulator scene: a pygame window (click to place the ball), or --headless to a CSV log and a plot."


def add_arguments(parser):
    from sim.scenes import SCENES

    parser.add_argument("name", choices=sorted(SCENES), help="the scene")
    parser.add_argument("--headless", action="store_true", help="no window: run, then write a CSV log and plots")
    parser.add_argument("--seconds", type=float, default=3.0, help="simulated time for --headless (s)")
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


def run(args):
    import matplotlib
    from sim.scenes import default_controller

    make = _builder(args)
    options = {"control_period": args.control_period, "latency": args.latency}
    if not args.headless:
        import os
        os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")
        import pygame
        from sim.viewer import run_window
        try:
            run_window(make, default_controller, **options)
        except pygame.error as exc:          # no screen (a server, a container): say what to do
            print(f"course sim: cannot open a window ({exc}); run with --headless to write files instead")
            return 1
        return 0
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from sim import run as simulate
    from sim.draw import snapshot

    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    scene = make()
    rec = simulate(scene, default_controller(scene), args.seconds, **options)
    rec.to_csv(out / f"{args.name}.csv")
    fig, axes = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    rec.plot("actual", ax=axes[0], title=f"{args.name}: positions (dashed: references)")
    rec.plot("torque", ax=axes[1], title=f"{args.name}: torques applied")
    fig.tight_layout()
    fig.savefig(out / f"{args.name}.png", dpi=100)
    plt.close(fig)
    snapshot(scene, out / f"{args.name}-final.png")
    print(f"{args.name}: {len(rec)} steps of {args.seconds} s -> {out / (args.name + '.csv')}, "
          f"{out / (args.name + '.png')}, {out / (args.name + '-final.png')}")
    return 0
