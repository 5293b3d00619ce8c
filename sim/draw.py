"""Drawing a scene without a window: matplotlib artists, frames for an inline animation, PNG snapshots.

For Roger a frame also shows what the window's panel shows (:mod:`sim.bench`): the two eye images as
strips (ball red, hands blue), the phase and the arm, and the triangulated estimate against the ball.
"""
from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.animation import FuncAnimation
from matplotlib.patches import Circle

from .bench import bench_state
from .simulation import Simulation

__all__ = ["draw_scene", "draw_eye_strips", "draw_bench", "capture", "animate", "animation_html", "snapshot"]

#: RGB (0..1) of the eye-image labels: background, ball, hand (the window's colours).
_STRIP_RGB = np.array([(235, 235, 235), (220, 30, 30), (65, 105, 225)]) / 255.0
_ESTIMATE = (0.0, 160 / 255, 60 / 255)


def draw_scene(ax, items, bounds, title=None):
    """Draw a scene's ``draw_items()`` in ``ax`` (metres on both axes).

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Axes to draw in (cleared first).
    items : list of tuple
        As returned by ``Scene.draw_items()``.
    bounds : tuple of float
        ``(xmin, xmax, ymin, ymax)`` in m.
    title : str, optional
        Axes title.

    Returns
    -------
    matplotlib.axes.Axes

    Examples
    --------
    >>> from sim.scenes import build
    >>> scene = build("two_link_arm")
    >>> _, ax = plt.subplots()
    >>> draw_scene(ax, scene.draw_items(), scene.bounds, "arm").get_xlabel()
    'x [m]'
    """
    ax.clear()
    for item in items:
        if item[0] == "circle":
            _, centre, radius, colour = item
            ax.add_patch(Circle(centre, radius, color=colour, alpha=0.8))
        else:
            _, a, b, width, colour = item
            ax.plot([a[0], b[0]], [a[1], b[1]], color=colour, lw=max(1.0, 120 * width), solid_capstyle="round")
    ax.set_xlim(bounds[0], bounds[1])
    ax.set_ylim(bounds[2], bounds[3])
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    if title:
        ax.set_title(title)
    return ax


def draw_eye_strips(ax, images):
    """Draw the two eye images as two strips (left eye on top), pixel 127 at the left as in the window.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Axes to draw in (cleared first).
    images : tuple of array_like
        ``(left, right)`` images of labels 0 (background), 1 (ball), 2 (hand).

    Returns
    -------
    matplotlib.image.AxesImage

    Examples
    --------
    >>> _, ax = plt.subplots()
    >>> im = draw_eye_strips(ax, (np.r_[np.zeros(64), np.ones(64)], np.zeros(128)))
    >>> im.get_array().shape, im.get_array()[0, 0].round(3).tolist()     # the ball is on the left eye's left
    ((2, 128, 3), [0.863, 0.118, 0.118])
    """
    ax.clear()
    labels = np.array([np.asarray(image, dtype=int)[::-1] for image in images])
    im = ax.imshow(_STRIP_RGB[np.clip(labels, 0, 2)], aspect="auto", interpolation="nearest")
    ax.axvline(len(labels[0]) / 2 - 0.5, color="k", lw=0.6)
    ax.set_yticks([0, 1], ["left eye", "right eye"])
    ax.set_xticks([])
    ax.set_xlabel("eye images (red: ball, blue: hand)")
    return im


def draw_bench(ax, strips_ax, state):
    """Add the bench's view of Roger to a drawn scene: estimate against ball, phase, arm, eye strips.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        The world, already drawn by :func:`draw_scene`.
    strips_ax : matplotlib.axes.Axes or None
        Where the eye strips go (skipped when None or when the state has no images).
    state : sim.bench.BenchState
        What to show.

    Returns
    -------
    str
        The text added to the world axes, a line each: phase and arm, estimate, contact force.

    Examples
    --------
    >>> from sim.roger import RogerScene
    >>> scene = RogerScene(ball=(0.8, 0.5))
    >>> fig, (ax, strips) = plt.subplots(2, 1)
    >>> _ = draw_scene(ax, scene.draw_items(), scene.bounds)
    >>> draw_bench(ax, strips, bench_state(scene, scene.default_controller())).splitlines()
    ['phase look, arm -', 'estimate -']
    """
    parts = []
    if state.phase is not None:
        parts.append(f"phase {state.phase}, arm {state.arm or '-'}")
    if state.ball is not None:
        if state.estimate is None:
            parts.append("estimate -")
        else:
            (ex, ey), (bx, by) = state.estimate, state.ball
            ax.plot([ex, bx], [ey, by], color=_ESTIMATE, lw=0.8)
            ax.plot([ex], [ey], "x", color=_ESTIMATE, ms=9, mew=2, label="estimate")
            parts.append(f"estimate ({ex:.2f}, {ey:.2f}) m, off by {1000 * state.estimate_error:.0f} mm")
    if state.contact_force is not None and any(f > 0 for f in state.contact_force):
        parts.append("contact {:.0f} N, {:.0f} N".format(*state.contact_force))
    text = "\n".join(parts)
    if text:
        ax.text(0.02, 0.98, text, transform=ax.transAxes, va="top", fontsize="small")
    if strips_ax is not None and state.images is not None:
        draw_eye_strips(strips_ax, state.images)
    return text


def capture(scene, controller, seconds, every=40, **run_options):
    """Run ``scene`` and keep a drawing of it, and what the bench shows, every ``every`` steps.

    Parameters
    ----------
    scene, controller, seconds
        As for :func:`sim.run`.
    every : int, optional
        Steps between frames (40 steps of 1 ms make 25 frames per second).
    **run_options
        ``dt``, ``control_period``, ``latency`` for :func:`sim.run`.

    Returns
    -------
    recorder : sim.Recorder
        The run's history.
    frames : list of (float, list, sim.bench.BenchState)
        ``(time, draw_items, state)``: the state carries Roger's phase, eye images and estimate.

    Examples
    --------
    >>> from sim.direct_drive import DirectDriveScene
    >>> rec, frames = capture(DirectDriveScene(), lambda t, s: [0.01], 0.2, every=50)
    >>> len(frames), len(rec), frames[0][2].phase
    (4, 200, None)
    """
    frames = []
    simulation = Simulation(scene, controller, **run_options)
    n = int(round(seconds / simulation.dt))
    done = 0
    while done < n:
        chunk = min(every, n - done)
        frames.append((scene.time, scene.draw_items(), bench_state(scene, controller)))
        simulation.advance(chunk)
        done += chunk
    return simulation.recorder, frames


def animate(frames, bounds, title="", interval=40):
    """Build a matplotlib animation of captured frames.

    Parameters
    ----------
    frames : list of tuple
        From :func:`capture`: ``(time, draw_items, state)``, or ``(time, draw_items)``. When the
        states have eye images (Roger) the eye strips are drawn under the world.
    bounds : tuple of float
        Drawing limits, m.
    title : str, optional
        Shown with the time of each frame.
    interval : int, optional
        Milliseconds between frames.

    Returns
    -------
    matplotlib.animation.FuncAnimation
        One animation frame per captured frame; its figure is already closed, so nothing
        is shown until the animation is saved or rendered.

    Examples
    --------
    >>> from sim.direct_drive import DirectDriveScene
    >>> _, frames = capture(DirectDriveScene(), lambda t, s: [0.01], 0.02, every=10)
    >>> anim = animate(frames, DirectDriveScene.bounds)
    >>> type(anim).__name__, len(anim.to_jshtml()) > 1000
    ('FuncAnimation', True)
    """
    states = [frame[2] if len(frame) > 2 else None for frame in frames]
    eyes = any(s is not None and s.images is not None for s in states)
    if eyes:            # every frame becomes a PNG: keep them light
        fig, (ax, strips) = plt.subplots(2, 1, figsize=(5, 6), dpi=72, height_ratios=(5, 1), layout="constrained")
    else:
        (fig, ax), strips = plt.subplots(figsize=(5, 5), dpi=72), None

    def show(k):
        t, items = frames[k][0], frames[k][1]
        draw_scene(ax, items, bounds, title=f"{title}  t = {t:.2f} s".strip())
        if states[k] is not None:
            draw_bench(ax, strips, states[k])
        return []

    anim = FuncAnimation(fig, show, frames=len(frames), interval=interval, blit=False)
    plt.close(fig)
    return anim


def animation_html(frames, bounds, title="", interval=40):
    """Return an inline HTML/JavaScript player of the frames (no ffmpeg needed).

    In a notebook: ``IPython.display.HTML(animation_html(frames, scene.bounds))``.

    Parameters
    ----------
    frames : list of tuple
        From :func:`capture`.
    bounds : tuple of float
        Drawing limits ``(xmin, xmax, ymin, ymax)``, m.
    title : str, optional
        Shown with the time of each frame.
    interval : int, optional
        Milliseconds between frames.

    Returns
    -------
    str
        HTML made by ``FuncAnimation.to_jshtml``, with the player's web-font icons replaced
        by plain characters so it works offline.

    Examples
    --------
    >>> from sim.direct_drive import DirectDriveScene
    >>> _, frames = capture(DirectDriveScene(), lambda t, s: [0.01], 0.02, every=10)
    >>> html = animation_html(frames, DirectDriveScene.bounds)
    >>> "<script" in html, "font-awesome" in html
    (True, False)
    """
    html = animate(frames, bounds, title, interval).to_jshtml(default_mode="once")
    return _offline_player(html)


# matplotlib's player draws its buttons with Font Awesome from a CDN; offline that is a failed request
# and blank buttons, so the stylesheet is dropped and each icon becomes a plain character.
_PLAYER_ICONS = {
    "fa fa-minus": "\u2212", "fa fa-plus": "+", "fa fa-fast-backward": "\u23ee", "fa fa-step-backward": "\u23f4|",
    "fa fa-play fa-flip-horizontal": "\u25c0", "fa fa-pause": "\u23f8", "fa fa-play": "\u25b6",
    "fa fa-step-forward": "|\u23f5", "fa fa-fast-forward": "\u23ed",
}


def _offline_player(html):
    import re

    html = re.sub(r'<link rel="stylesheet"\s+href="https?://[^"]*font-awesome[^"]*">', "", html)
    return re.sub(r'<i class="(fa [^"]+)"></i>', lambda m: _PLAYER_ICONS.get(m.group(1), "\u2022"), html)


def snapshot(scene, path, title=None):
    """Save a PNG drawing of the scene as it is now.

    Parameters
    ----------
    scene : sim.scene.Scene
        The scene.
    path : str or pathlib.Path
        PNG file to write.
    title : str, optional
        Figure title (the scene's name and time by default).

    Returns
    -------
    None
        The file is written and the figure closed.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> from sim.scenes import build
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "roger.png"
    >>> snapshot(build("roger", ball=(0.8, 0.5)), path)
    >>> path.stat().st_size > 1000
    True
    """
    fig, ax = plt.subplots(figsize=(5, 5))
    draw_scene(ax, scene.draw_items(), scene.bounds, title or f"{scene.name} at t = {scene.time:.2f} s")
    fig.savefig(path, dpi=100, bbox_inches="tight")
    plt.close(fig)
