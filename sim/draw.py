"""Drawing a scene without a window: matplotlib artists, frames for an inline animation, PNG snapshots."""
from __future__ import annotations

import matplotlib.pyplot as plt
from matplotlib.animation import FuncAnimation
from matplotlib.patches import Circle

from .runner import Simulation

__all__ = ["draw_scene", "capture", "animate", "animation_html", "snapshot"]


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


def capture(scene, controller, seconds, every=40, **run_options):
    """Run ``scene`` and keep a drawing of it every ``every`` steps.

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
    frames : list of (float, list)
        ``(time, draw_items)`` pairs.

    Examples
    --------
    >>> from sim.direct_drive import DirectDriveScene
    >>> rec, frames = capture(DirectDriveScene(), lambda t, s: [0.01], 0.2, every=50)
    >>> len(frames), len(rec)
    (4, 200)
    """
    frames = []
    simulation = Simulation(scene, controller, **run_options)
    n = int(round(seconds / simulation.dt))
    done = 0
    while done < n:
        chunk = min(every, n - done)
        frames.append((scene.time, scene.draw_items()))
        simulation.advance(chunk)
        done += chunk
    return simulation.recorder, frames


def animate(frames, bounds, title="", interval=40):
    """Build a matplotlib animation of captured frames.

    Parameters
    ----------
    frames : list of (float, list)
        From :func:`capture`.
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
    fig, ax = plt.subplots(figsize=(5, 5), dpi=72)     # every frame becomes a PNG: keep them light

    def show(k):
        t, items = frames[k]
        draw_scene(ax, items, bounds, title=f"{title}  t = {t:.2f} s".strip())
        return []

    anim = FuncAnimation(fig, show, frames=len(frames), interval=interval, blit=False)
    plt.close(fig)
    return anim


def animation_html(frames, bounds, title="", interval=40):
    """Return an inline HTML/JavaScript player of the frames (no ffmpeg needed).

    In a notebook: ``IPython.display.HTML(animation_html(frames, scene.bounds))``.

    Parameters
    ----------
    frames : list of (float, list)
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
