"""The pygame window driven as a user drives it: SDL's dummy video driver, mouse and key events posted to
the queue, assertions on simulated time (never the wall clock)."""
import os

os.environ["SDL_VIDEODRIVER"] = "dummy"
os.environ.setdefault("SDL_AUDIODRIVER", "dummy")
os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")

import csv
import math

import pygame
import pytest

from autograder.checks.lab7 import TOUCH_LIMIT
from course.layout import KIT_ROOT
from course.models import roger as R
from sim.reach import DEFAULT_GAINS, LookAndReach
from sim.scenes import build
from sim.viewer import GAIN_STEP, KEY_HELP, run_window
from sim.viewer.chart import CHART_COLOURS
from sim.viewer.panel import STRIP_COLOURS
from sim.viewer.world import ESTIMATE_COLOUR, WorldView

SIZE = 400                       # world pixels: small, the drawing is not what costs here
FPS = 50                         # the window's default: 20 steps of 1 ms per frame
SCREENSHOT = KIT_ROOT / "build" / "artifacts" / "roger-window.png"
RED, BLUE = STRIP_COLOURS[1], STRIP_COLOURS[2]


def roger_with_ball(ball=(0.8, 0.5)):
    """The scene ``course sim roger`` opens on: Roger and a ball in front of him."""
    def make():
        scene = build("roger")
        scene.place_ball(*ball)
        return scene
    return make


def pixel(xy):
    return WorldView(R.WORLD, SIZE).to_pixels(xy)


def click(xy, button=1, mod=0):
    return pygame.event.Event(pygame.MOUSEBUTTONDOWN, button=button, pos=pixel(xy), mod=mod)


def key(k):
    return pygame.event.Event(pygame.KEYDOWN, key=k, mod=0)


class Script:
    """Steps ``(when(bench) -> bool, events, note)``: each step's events are posted to pygame's queue in the
    first frame its condition holds (after the previous step), and the bench's state is noted then."""

    def __init__(self, *steps):
        self.steps, self.k, self.notes = list(steps), 0, {}

    def __call__(self, bench, screen):
        if self.k < len(self.steps):
            when, events, note = self.steps[self.k]
            if when(bench):
                if note:
                    self.notes[note] = {"t": bench.scene.time, "phase": bench.controller.phase,
                                        "message": bench.message, "screen": screen.copy(),
                                        "layout": dict(bench.layout),
                                        "events": list(bench.simulation.recorder.events),
                                        "reference": list(getattr(bench.controller, "reference", []))}
                for event in events:
                    pygame.event.post(event)
                self.k += 1

    @property
    def done(self):
        return self.k == len(self.steps)


def colours_in(surface, rect, step=1):
    return {tuple(surface.get_at((x, y))[:3]) for x in range(rect.left, rect.right, step)
            for y in range(rect.top, rect.bottom, step)}


def near(ball, xy):
    """A click lands on a pixel: the ball is within a pixel of where it was aimed."""
    return ball is not None and math.dist(ball, xy) < 2.0 / WorldView(R.WORLD, SIZE).scale


def frames_for(seconds):
    return int(math.ceil(seconds * FPS)) + 5


def second_ball_touch(make_controller):
    """Let Roger touch the first ball, click a second one in front of him (right arm's side), and return
    (simulated seconds from the click to the touch or None, the script)."""
    second = (0.8, -0.63)
    touched = {}

    def touching_second(bench):
        if near(bench.scene.ball, second) and bench.controller.phase == "touch" and bench.scene.contact[1]:
            touched.setdefault("t", bench.controller.contact_time)
            return True
        return False

    script = Script(
        (lambda b: b.controller.phase == "touch", [click(second)], "first touch"),
        (lambda b: near(b.scene.ball, second), [], "clicked"),
        (lambda b: touching_second(b) or b.scene.time > script.notes["clicked"]["t"] + TOUCH_LIMIT,
         [key(pygame.K_q)], "end"))
    run_window(roger_with_ball(), make_controller, size=SIZE, fps=FPS, on_frame=script,
               max_frames=frames_for(2.0 + TOUCH_LIMIT))
    assert script.done, "the window closed before the script ended (Q not handled?)"
    assert script.notes["first touch"]["phase"] == "touch"
    t_click = next(t for t, what in script.notes["clicked"]["events"] if what == "ball placed")
    return (None if "t" not in touched else touched["t"] - t_click), script


def test_a_click_in_front_of_roger_is_touched_within_the_labs_limit():
    delay, script = second_ball_touch(lambda scene: scene.default_controller())
    end = script.notes["end"]
    assert delay is not None, (f"no arm touched the clicked ball within {TOUCH_LIMIT} s: at t = {end['t']:.2f} s "
                               f"the phase is {end['phase']!r}")
    assert 0.0 < delay <= TOUCH_LIMIT
    assert end["reference"][2:4] == list(R.HOME[2:4])        # the arm that touched the first ball went home
    assert script.notes["clicked"]["message"].endswith("m: Roger looks, then reaches")


def test_the_click_test_catches_the_old_bug():
    """Before the fix the eyes stayed on the old ball and never found the new one: no arm moved."""
    delay, script = second_ball_touch(lambda scene: LookAndReach(search=False))
    assert delay is None
    assert script.notes["end"]["phase"] == "look"


@pytest.mark.parametrize("where, says", [
    ((-0.8, 0.5), "Roger cannot look there"),
    ((-0.5, -1.2), "Roger cannot look there"),
    ((0.2, 1.5), "out of reach"),
    ((0.05, 0.05), "ball not placed"),               # on Roger's body
])
def test_a_click_where_roger_cannot_see_or_reach_says_so(where, says):
    script = Script((lambda b: True, [click(where)], None),
                    (lambda b: True, [], "after"),
                    (lambda b: True, [key(pygame.K_q)], None))
    run_window(roger_with_ball(), lambda scene: scene.default_controller(), size=SIZE, on_frame=script,
               max_frames=10)
    after = script.notes["after"]
    assert says in after["message"]
    # the message is drawn in the panel, in its own colour
    panel = pygame.Rect(SIZE, 0, after["screen"].get_width() - SIZE, SIZE)
    assert (190, 60, 0) in colours_in(after["screen"], panel)


def test_space_pauses_r_resets_and_q_quits():
    script = Script((lambda b: b.scene.time > 0.1, [key(pygame.K_SPACE)], None),
                    (lambda b: True, [], "paused"),
                    (lambda b: True, [], "still paused"),
                    (lambda b: True, [key(pygame.K_SPACE)], None),
                    (lambda b: True, [], "running"),
                    (lambda b: True, [click((0.8, -0.63))], None),
                    (lambda b: True, [key(pygame.K_r)], None),
                    (lambda b: True, [], "reset"),
                    (lambda b: True, [key(pygame.K_q)], None))
    rec = run_window(roger_with_ball(), lambda scene: scene.default_controller(), size=SIZE, on_frame=script,
                     max_frames=100)
    n = script.notes
    assert n["still paused"]["t"] == n["paused"]["t"]
    assert n["running"]["t"] == pytest.approx(n["paused"]["t"] + 0.02)
    assert n["reset"]["t"] == pytest.approx(0.02) and n["reset"]["phase"] == "look"
    assert script.done and len(rec) == 20 * 2           # two frames after the reset, then Q


def test_the_window_screenshot_shows_what_roger_sees():
    """Kept at build/artifacts/roger-window.png: the world, the eye strips, the estimate, the chart."""
    script = Script((lambda b: True, [key(pygame.K_e)], None),
                    (lambda b: b.controller.phase == "touch", [], "touch"),
                    (lambda b: True, [key(pygame.K_q)], None))
    run_window(roger_with_ball(), lambda scene: scene.default_controller(), size=SIZE, on_frame=script,
               max_frames=frames_for(2.0))
    shot, layout = script.notes["touch"]["screen"], script.notes["touch"]["layout"]
    SCREENSHOT.parent.mkdir(parents=True, exist_ok=True)
    pygame.image.save(shot, str(SCREENSHOT))
    assert SCREENSHOT.stat().st_size > 5000
    for eye in ("left_eye", "right_eye"):
        seen = colours_in(shot, layout[eye])
        assert RED in seen, f"{eye}: the ball in view is not drawn red"
    assert BLUE in colours_in(shot, layout["left_eye"])       # the touching hand is in the left eye's view
    assert ESTIMATE_COLOUR in colours_in(shot, layout["world"], step=1)
    chart = colours_in(shot, layout["chart"])
    assert sum(c in chart for c in CHART_COLOURS) >= 4     # the moving joints' lines (the right arm holds)
    reloaded = pygame.image.load(str(SCREENSHOT))
    assert reloaded.get_size() == shot.get_size()


def test_e_toggles_the_error_chart():
    script = Script((lambda b: True, [key(pygame.K_e)], None),
                    (lambda b: True, [], "on"),
                    (lambda b: True, [key(pygame.K_e)], None),
                    (lambda b: True, [], "off"),
                    (lambda b: True, [key(pygame.K_q)], None))
    run_window(roger_with_ball(), lambda scene: scene.default_controller(), size=SIZE, on_frame=script,
               max_frames=20)
    assert "chart" in script.notes["on"]["layout"] and "chart" not in script.notes["off"]["layout"]


def test_shift_click_sets_an_arm_goal_without_looking():
    goal = (0.7, -0.6)
    script = Script((lambda b: True, [click(goal, mod=pygame.KMOD_SHIFT)], None),
                    (lambda b: True, [], "aimed"),
                    (lambda b: b.scene.time > script.notes["aimed"]["t"] + 1.5, [key(pygame.K_q)], "end"))
    holder = {}

    def make_controller(scene):
        holder["c"] = scene.default_controller()
        return holder["c"]
    run_window(roger_with_ball(), make_controller, size=SIZE, on_frame=script, max_frames=frames_for(2.0))
    assert script.notes["aimed"]["phase"] == "reach"
    assert "the right arm reaches without looking" in script.notes["aimed"]["message"]
    assert holder["c"].estimate is None                      # nothing was triangulated
    hands = R.hand_positions(holder["c"].reference)          # the goal the arm was given...
    assert math.dist(hands[1], goal) < 1e-6


def _overshoot_after_goal(keys):
    """Peak overshoot (rad) of the right shoulder after an arm goal, with ``keys`` pressed first."""
    goal = (0.7, -0.6)
    script = Script((lambda b: True, [key(k) for k in keys], None),
                    (lambda b: True, [click(goal, mod=pygame.KMOD_SHIFT)], None),
                    (lambda b: True, [], "aimed"),
                    (lambda b: b.scene.time > script.notes["aimed"]["t"] + 1.0, [key(pygame.K_q)], "end"))
    rec = run_window(roger_with_ball((0.8, 0.5)), lambda scene: scene.default_controller(), size=SIZE,
                     on_frame=script, max_frames=frames_for(1.5))
    t0 = script.notes["aimed"]["t"]
    keep = rec.time >= t0
    q, ref = rec.actual[keep, 4], rec.reference[keep, 4]
    start, target = q[0], ref[-1]
    return max(0.0, max((v - target) * math.copysign(1.0, target - start) for v in q)), rec


def test_arrow_keys_nudge_the_gains_and_the_student_feels_the_damping():
    base, _ = _overshoot_after_goal([])
    soft, _ = _overshoot_after_goal([pygame.K_LEFT] * 6)          # kd / 1.25^6: under-damped
    assert soft > base + 0.02, (base, soft)
    script = Script((lambda b: True, [key(pygame.K_UP)] * 3 + [key(pygame.K_LEFT)], None),
                    (lambda b: True, [], "arm"),
                    (lambda b: True, [key(pygame.K_g), key(pygame.K_DOWN)], None),
                    (lambda b: True, [], "eye"),
                    (lambda b: True, [key(pygame.K_r)], None),
                    (lambda b: True, [], "reset"),
                    (lambda b: True, [key(pygame.K_q)], None))
    controllers = []

    def make_controller(scene):
        controllers.append(scene.default_controller())
        return controllers[-1]
    run_window(roger_with_ball(), make_controller, size=SIZE, on_frame=script, max_frames=20)
    kp, kd = DEFAULT_GAINS["arm"]
    ekp, ekd = DEFAULT_GAINS["eye"]
    assert controllers[0].gains["arm"] == pytest.approx((kp * GAIN_STEP ** 3, kd / GAIN_STEP))
    assert script.notes["eye"]["message"].startswith("eye gains")
    assert controllers[0].gains["eye"] == pytest.approx((ekp / GAIN_STEP, ekd))
    assert len(controllers) == 2                                # R: a new controller, with the nudged gains
    for part in ("arm", "eye"):
        assert controllers[1].gains[part] == pytest.approx(controllers[0].gains[part])


def test_seconds_closes_the_window_and_record_writes_the_session(tmp_path):
    path = tmp_path / "session.csv"
    rec = run_window(roger_with_ball(), lambda scene: scene.default_controller(), size=SIZE, seconds=0.6,
                     record=path)
    assert len(rec) == 600
    rows = list(csv.DictReader(open(path)))
    assert len(rows) == 30                                    # one per 20 ms frame
    assert [float(r["time_s"]) for r in rows] == pytest.approx([0.02 * (k + 1) for k in range(30)])
    assert {r["phase"] for r in rows} == {"look", "reach", "touch"}
    last = rows[-1]
    assert (float(last["ball_x_m"]), float(last["ball_y_m"])) == (0.8, 0.5)
    assert math.dist((float(last["estimate_x_m"]), float(last["estimate_y_m"])), (0.8, 0.5)) < 0.02
    assert last["arm"] == "left"
    # a row is the state at the end of its frame: the reading the runner takes at the next step
    row, k = rows[-2], 580
    assert rec.time[k] == pytest.approx(float(row["time_s"]))
    for j, name in enumerate(R.DOF_NAMES):
        assert float(row[f"{name}_rad"]) == pytest.approx(rec.actual[k, j], abs=1e-7)
        assert float(row[f"{name}_error_rad"]) == pytest.approx(rec.error[k, j], abs=1e-7)


@pytest.mark.parametrize("mode", [[], ["--headless"]])
def test_course_sim_roger_record_writes_the_session_csv(mode, tmp_path):
    from coursekit.cli import main

    path = tmp_path / "roger-session.csv"
    assert main(["sim", "roger", "--seconds", "0.5", "--record", str(path), "--out", str(tmp_path)] + mode) == 0
    rows = list(csv.DictReader(open(path)))
    assert len(rows) == 25 and rows[-1]["time_s"] == "0.5000"
    assert set(rows[0]) >= {"time_s", "phase", "arm", "ball_x_m", "ball_y_m", "estimate_x_m", "estimate_y_m",
                            *(f"{n}_rad" for n in R.DOF_NAMES), *(f"{n}_error_rad" for n in R.DOF_NAMES)}
    assert rows[0]["phase"] == "look" and rows[0]["estimate_x_m"] == ""
    assert rows[-1]["phase"] == "touch" and rows[-1]["arm"] == "left"


def test_course_sim_says_when_the_record_file_cannot_be_written(tmp_path, capsys):
    from coursekit.cli import main

    missing = tmp_path / "no-such-dir" / "s.csv"
    assert main(["sim", "roger", "--seconds", "0.04", "--record", str(missing)]) == 2
    assert "no-such-dir" in capsys.readouterr().err and not missing.exists()



def test_lab7_tells_the_student_what_the_window_shows():
    """The lab's paragraph on the window names the keys the window has, and its numbers are the window's."""
    import argparse
    import inspect
    import json

    from coursekit.commands import sim as command

    cells = json.loads((KIT_ROOT / "solutions" / "lab7" / "lab7.ipynb").read_text(encoding="utf-8"))["cells"]
    text = next("".join(c["source"]) for c in cells if "".join(c["source"]).startswith("**Roger's window.**"))
    parser = argparse.ArgumentParser()
    command.add_arguments(parser)
    defaults = parser.parse_args(["roger"])
    fps = inspect.signature(run_window).parameters["fps"].default
    assert f"every {defaults.control_period} ms" in text and f"one row per {1000 // fps} ms" in text
    assert f"by\n{GAIN_STEP:g}" in text or f"by {GAIN_STEP:g}" in text
    for key, named in (("shift-click", "shift-click"), ("G:", "G switches"), ("E:", "E toggles"),
                       ("space:", "space pauses"), ("R:", "R starts again"), ("Q:", "Q closes"),
                       ("up/down: kp", "up and down arrows"), ("left/right: kd", "left and right")):
        assert key in KEY_HELP and named in text, (key, named)
    assert "--record" in text and "red: ball, blue: a hand" in text
