"""The world half of the window: metres to pixels, the scene's shapes, the ball estimate against the ball."""
from __future__ import annotations

__all__ = ["WorldView", "render_surface", "draw_estimate", "COLOURS", "ESTIMATE_COLOUR"]

#: Colour names of the scenes' shapes, as RGB.
COLOURS = {"steelblue": (70, 130, 180), "royalblue": (65, 105, 225), "red": (220, 30, 30),
          "black": (0, 0, 0), "grey": (128, 128, 128), "darkorange": (255, 140, 0),
          "sandybrown": (244, 164, 96)}
#: The triangulated estimate of the ball (a green cross: neither the ball nor an arm).
ESTIMATE_COLOUR = (0, 160, 60)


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
        colour = COLOURS.get(item[-1], (90, 90, 90))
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


def draw_estimate(surface, view, estimate, ball=None):
    """Mark the triangulated ball ``estimate`` (a cross) and, when given, a line to the true ``ball``.

    Parameters
    ----------
    surface : pygame.Surface
        The world drawing (after :func:`render_surface`).
    view : WorldView
        The metre-to-pixel mapping.
    estimate : tuple of float or None
        Estimated ball centre, m; nothing is drawn when None.
    ball : tuple of float, optional
        True ball centre, m: a thin line joins it to the estimate (its length is the error).

    Returns
    -------
    None

    Examples
    --------
    >>> import os; _ = os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")
    >>> import pygame
    >>> surface = pygame.Surface((100, 100)); _ = surface.fill((255, 255, 255))
    >>> view = WorldView((-1.0, 1.0, -1.0, 1.0), 100)
    >>> draw_estimate(surface, view, (0.5, 0.0), (0.6, 0.0))
    >>> surface.get_at(view.to_pixels((0.5, 0.0)))[:3] == ESTIMATE_COLOUR
    True
    """
    import pygame

    if estimate is None:
        return
    cx, cy = view.to_pixels(estimate)
    if ball is not None:
        pygame.draw.line(surface, ESTIMATE_COLOUR, (cx, cy), view.to_pixels(ball), 1)
    arm = 7
    pygame.draw.line(surface, ESTIMATE_COLOUR, (cx - arm, cy - arm), (cx + arm, cy + arm), 2)
    pygame.draw.line(surface, ESTIMATE_COLOUR, (cx - arm, cy + arm), (cx + arm, cy - arm), 2)
