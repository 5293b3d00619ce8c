"""A pygame window on a running scene: click to place the ball, space to pause, R to reset, Q to quit."""
from __future__ import annotations

import os

from .runner import Simulation

__all__ = ["WorldView", "run_window", "render_surface"]

_COLOURS = {"steelblue": (70, 130, 180), "royalblue": (65, 105, 225), "red": (220, 30, 30),
            "black": (0, 0, 0), "grey": (128, 128, 128), "darkorange": (255, 140, 0),
            "sandybrown": (244, 164, 96)}


class WorldView:
    """Map metres to pixels for a square window showing ``bounds``.

    Parameters
    ----------
    bounds : tuple of float
        ``(xmin, xmax, ymin, ymax)`` of the world shown, m.
    size : int, optional
        Width and height of the window in pixels; the longer side of ``bounds`` fills it.

    Examples
    --------
    >>> view = WorldView((-2.0, 2.0, -2.0, 2.0), 400)
    >>> view.to_pixels((0.0, 0.0)), view.to_world((200, 100))
    ((200, 200), (0.0, 1.0))
    """

    def __init__(self, bounds, size=700):
        self.bounds, self.size = bounds, size
        xmin, xmax, ymin, ymax = bounds
        self.scale = size / max(xmax - xmin, ymax - ymin)

    def to_pixels(self, p):
        """Convert a world point to window pixels (y grows downwards on screen).

        Parameters
        ----------
        p : sequence of float
            ``(x, y)`` in m.

        Returns
        -------
        tuple of int
            ``(column, row)`` in pixels, rounded.

        Examples
        --------
        >>> WorldView((-1.0, 1.0, -1.0, 1.0), 100).to_pixels((1.0, 1.0))
        (100, 0)
        """
        xmin, _, _, ymax = self.bounds
        return (int(round((p[0] - xmin) * self.scale)), int(round((ymax - p[1]) * self.scale)))

    def to_world(self, pixel):
        """Convert window pixels back to a world point.

        Parameters
        ----------
        pixel : sequence of float
            ``(column, row)`` in pixels.

        Returns
        -------
        tuple of float
            ``(x, y)`` in m.

        Examples
        --------
        >>> WorldView((-1.0, 1.0, -1.0, 1.0), 100).to_world((0, 100))
        (-1.0, -1.0)
        """
        xmin, _, _, ymax = self.bounds
        return (xmin + pixel[0] / self.scale, ymax - pixel[1] / self.scale)


def render_surface(surface, scene, view, status=""):
    """Draw ``scene`` on a pygame surface (works without a display).

    Parameters
    ----------
    surface : pygame.Surface
        What to draw on; it is cleared to white first.
    scene : sim.scene.Scene
        The scene; its ``draw_items()`` are drawn.
    view : WorldView
        The metre-to-pixel mapping.
    status : str, optional
        A line of text drawn at the top left (when pygame's font module is initialised).

    Returns
    -------
    None

    Examples
    --------
    >>> import os; _ = os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")
    >>> import pygame
    >>> from sim.direct_drive import DirectDriveScene
    >>> surface = pygame.Surface((100, 100))
    >>> render_surface(surface, DirectDriveScene(), WorldView(DirectDriveScene.bounds, 100))
    >>> surface.get_at((50, 50))[:3] != (255, 255, 255)
    True
    """
    import pygame

    surface.fill((255, 255, 255))
    for item in scene.draw_items():
        colour = _COLOURS.get(item[-1], (90, 90, 90))
        if item[0] == "circle":
            _, centre, radius, _ = item
            pygame.draw.circle(surface, colour, view.to_pixels(centre), max(1, int(radius * view.scale)))
        else:
            _, a, b, width, _ = item
            pygame.draw.line(surface, colour, view.to_pixels(a), view.to_pixels(b),
                             max(1, int(width * view.scale)))
    if status and pygame.font.get_init():
        font = pygame.font.Font(None, 22)
        surface.blit(font.render(status, True, (0, 0, 0)), (8, 8))


def run_window(build, make_controller, size=700, fps=50, max_frames=None, **run_options):
    """Open a window on a scene and run it in real time until closed.

    Parameters
    ----------
    build : callable
        ``build() -> Scene``; called again on reset (scenes are rebuilt, never copied).
    make_controller : callable
        ``make_controller(scene) -> controller``; called again on reset.
    size : int, optional
        Window width and height in pixels.
    fps : int, optional
        Frames per second (each frame advances the simulation by ``1/fps`` s).
    max_frames : int, optional
        Stop after this many frames (for tests; with ``SDL_VIDEODRIVER=dummy`` no window appears).
    **run_options
        ``dt``, ``control_period``, ``latency`` for the runner.

    Returns
    -------
    sim.Recorder
        The history since the last reset.

    Notes
    -----
    Left click: put the ball there (scenes with a ball). Space: pause or resume.
    R: reset. Q or Escape: quit.

    Examples
    --------
    With SDL's dummy video driver no window appears; three frames at 50 fps advance 60 ms:

    >>> import os; os.environ["SDL_VIDEODRIVER"] = "dummy"
    >>> from sim.scenes import build, default_controller
    >>> rec = run_window(lambda: build("direct_drive"), default_controller, size=100, max_frames=3)
    >>> len(rec)
    60
    """
    os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")
    import pygame

    pygame.display.init()            # only what the window needs (no audio device wanted)
    pygame.font.init()
    try:
        scene = build()
        simulation = Simulation(scene, make_controller(scene), **run_options)
        view = WorldView(scene.bounds, size)
        screen = pygame.display.set_mode((size, size))
        pygame.display.set_caption(f"course sim {scene.name} - click: ball, space: pause, R: reset, Q: quit")
        clock = pygame.time.Clock()
        paused, frames, running = False, 0, True
        steps_per_frame = max(1, int(round(1.0 / (fps * simulation.dt))))
        while running:
            for event in pygame.event.get():
                if event.type == pygame.QUIT:
                    running = False
                elif event.type == pygame.KEYDOWN:
                    if event.key in (pygame.K_q, pygame.K_ESCAPE):
                        running = False
                    elif event.key == pygame.K_SPACE:
                        paused = not paused
                    elif event.key == pygame.K_r:
                        scene = build()
                        simulation = Simulation(scene, make_controller(scene), **run_options)
                elif event.type == pygame.MOUSEBUTTONDOWN and event.button == 1:
                    try:
                        scene.place_ball(*view.to_world(event.pos))
                    except ValueError as exc:      # outside the world or on Roger: say so, carry on
                        print(f"ball not placed: {exc}")
                    else:
                        forget = getattr(simulation.controller, "forget", None)
                        if forget:
                            forget()
                        simulation.recorder.mark(scene.time, "ball placed")
            if not running:
                break
            if not paused:
                simulation.advance(steps_per_frame)
            status = f"t = {scene.time:6.2f} s" + ("  (paused)" if paused else "")
            render_surface(screen, scene, view, status)
            pygame.display.flip()
            frames += 1
            if max_frames is not None and frames >= max_frames:
                break
            clock.tick(fps if max_frames is None else 0)
        return simulation.recorder
    finally:
        pygame.quit()
