"""The pygame viewer without a screen, the headless command line, inline animation and the ball placer."""
import os

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
os.environ.setdefault("SDL_AUDIODRIVER", "dummy")

import csv

import pytest

from coursekit.cli import main
from sim.draw import animation_html, capture
from sim.notebook import BallPlacer
from sim.scenes import SCENES, build, default_controller
from sim.viewer import WorldView, run_window


def test_window_runs_headless_and_a_click_places_the_ball():
    import pygame
    pygame.init()
    view = WorldView(build("roger").bounds, 400)
    clicks = [pygame.event.Event(pygame.MOUSEBUTTONDOWN, button=1, pos=view.to_pixels((0.9, 0.4))),
              pygame.event.Event(pygame.KEYDOWN, key=pygame.K_SPACE)]
    scenes = []

    def make():
        scenes.append(build("roger"))
        return scenes[-1]

    pygame.display.set_mode((400, 400))
    for e in clicks:
        pygame.event.post(e)
    rec = run_window(make, default_controller, size=400, max_frames=10)
    assert scenes[-1].ball == pytest.approx((0.9, 0.4), abs=0.01)
    assert [text for _, text in rec.events] == ["ball placed"]
    assert len(rec) == 0                 # paused from the first frame on
    rec = run_window(make, default_controller, size=400, max_frames=10)
    assert len(rec) == 10 * 20           # 20 steps of 1 ms per frame at 50 frames per second


@pytest.mark.parametrize("name", sorted(SCENES))
def test_headless_command_writes_csv_and_plots(name, tmp_path):
    assert main(["sim", name, "--headless", "--seconds", "0.2", "--out", str(tmp_path)]) == 0
    rows = list(csv.reader(open(tmp_path / f"{name}.csv")))
    assert len(rows) == 201 and rows[0][0] == "time_s"
    assert (tmp_path / f"{name}.png").stat().st_size > 1000
    assert (tmp_path / f"{name}-final.png").stat().st_size > 1000


def test_inline_animation_is_self_contained_html():
    scene = build("two_link_arm")
    rec, frames = capture(scene, default_controller(scene), 0.2, every=50)
    html = animation_html(frames, scene.bounds, "two-link arm")
    assert len(frames) == 4 and "<script" in html and "ffmpeg" not in html.lower()


def test_ball_placer_without_a_front_end():
    placer = BallPlacer(lambda: build("roger"), default_controller, seconds=0.1)
    assert placer.place(2.5, 0.0, show=False) is None       # outside the world: refused
    rec = placer.place(0.9, 0.4, show=False)
    assert len(rec) == 100 and placer.recorder is rec


def test_ball_placer_click_path_with_ipympl():
    pytest.importorskip("ipympl")
    import subprocess
    import sys
    code = (
        "import matplotlib; matplotlib.use('module://ipympl.backend_nbagg')\n"
        "from sim.notebook import BallPlacer\n"
        "from sim.scenes import build, default_controller\n"
        "p = BallPlacer(lambda: build('roger'), default_controller, seconds=0.05)\n"
        "class Click: xdata, ydata = 0.8, 0.5\n"
        "p._on_click(Click())\n"
        "print('steps', len(p.recorder))\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert "steps 50" in out.stdout


def test_window_reset_rebuilds_the_scene_and_q_quits():
    import pygame
    pygame.display.init()
    pygame.display.set_mode((200, 200))
    built = []

    def make():
        built.append(build("direct_drive"))
        return built[-1]
    pygame.event.post(pygame.event.Event(pygame.KEYDOWN, key=pygame.K_r))
    pygame.event.post(pygame.event.Event(pygame.KEYDOWN, key=pygame.K_q))
    rec = run_window(make, default_controller, size=200, max_frames=50)
    assert len(built) == 2                 # built once at the start, once more on R
    assert len(rec) == 0                   # Q in the first frame: nothing simulated after the reset


def test_inline_player_needs_no_network():
    """The animation player must not fetch its icon font from a CDN (students may be offline)."""
    import re

    from sim.controllers import PD
    from sim.draw import animation_html, capture
    from sim.scenes import build

    scene = build("direct_drive")
    _, frames = capture(scene, PD([1.0], [0.1], [1.0]), seconds=0.08, every=40)
    html = animation_html(frames, scene.bounds, title="two frames")
    assert not re.search(r"(?:href|src)=\"https?://", html)
    assert 'class="fa ' not in html and "\u25b6" in html


def test_roger_animation_frames_show_phase_eye_strips_and_estimate():
    """The Jupyter viewer's frames carry what the window's panel shows, and a frame draws it."""
    import matplotlib.pyplot as plt
    import numpy as np

    from sim.draw import draw_bench, draw_scene

    placer = BallPlacer(lambda: build("roger"), default_controller, seconds=0.6)
    placer.place(0.8, 0.5, show=False)
    states = [frame[2] for frame in placer.frames]
    assert [s.phase for s in states][0] == "look" and states[-1].phase == "touch" and states[-1].arm == "left"
    fig, (ax, strips) = plt.subplots(2, 1)
    t, items, state = placer.frames[-1]
    draw_scene(ax, items, build("roger").bounds)
    text = draw_bench(ax, strips, state)
    phase, estimate, contact = text.split("\n")
    assert phase == "phase touch, arm left" and estimate.startswith("estimate (") and "off by" in estimate
    assert contact.startswith("contact ")
    shown = strips.images[0].get_array()                # the strips' RGB: red where the ball is seen
    assert shown.shape == (2, 128, 3)
    red = np.all(np.isclose(shown, np.array([220, 30, 30]) / 255), axis=-1)
    assert red[0].any() and red[1].any()
    marker = [line for line in ax.lines if line.get_label() == "estimate"]
    assert marker and tuple(marker[0].get_xydata()[0]) == pytest.approx(state.estimate)
    plt.close(fig)
    html = animation_html(placer.frames[::10], build("roger").bounds)
    assert "<script" in html


def test_ball_placer_says_why_roger_cannot_reach():
    placer = BallPlacer(lambda: build("roger"), default_controller, seconds=0.02)
    placer.place(-0.8, 0.5, show=False)
    assert "Roger cannot look there" in placer.message
