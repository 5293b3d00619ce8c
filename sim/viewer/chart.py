"""A live strip chart of every joint's error (lab 7's part e figure, drawn while the scene runs)."""
from __future__ import annotations

import math

__all__ = ["CHART_COLOURS", "recent_errors", "draw_error_chart"]

#: One colour per joint, in ``dof_names`` order (matplotlib's first six).
CHART_COLOURS = ((31, 119, 180), (255, 127, 14), (44, 160, 44), (214, 39, 40), (148, 103, 189), (140, 86, 75))


def recent_errors(recorder, seconds=3.0, points=200):
    """The last ``seconds`` of the recorder's errors, angles wrapped, thinned to about ``points`` samples.

    Parameters
    ----------
    recorder : sim.Recorder
        The running simulation's recorder (its rows are read directly: no arrays are built).
    seconds : float, optional
        Length of the window, s.
    points : int, optional
        About how many samples to keep.

    Returns
    -------
    list of (float, tuple of float)
        ``(time, errors)`` pairs; steps without a reference are left out.

    Examples
    --------
    >>> from sim import run
    >>> from sim.roger import RogerScene
    >>> scene = RogerScene(ball=(0.8, 0.5))
    >>> rec = run(scene, scene.default_controller(), 0.1, control_period=5)
    >>> samples = recent_errors(rec, seconds=0.05, points=10)     # 51 steps of 1 ms, every fifth one
    >>> len(samples), len(samples[0][1])
    (11, 6)
    """
    rows = recorder.rows
    if not rows:
        return []
    t_end = rows[-1][0]
    first = len(rows) - 1
    while first > 0 and rows[first - 1][0] >= t_end - seconds:
        first -= 1
    stride = max(1, (len(rows) - first) // points)
    units = recorder.dof_units
    out = []
    for t, q, _, reference, _, _ in rows[first::stride]:
        if reference is None:
            continue
        out.append((t, tuple((r - x + math.pi) % (2 * math.pi) - math.pi if u == "rad" else r - x
                             for r, x, u in zip(reference, q, units))))
    return out


def draw_error_chart(surface, rect, recorder, seconds=3.0, names=None):
    """Draw the errors of the last ``seconds`` in ``rect``: one line per joint, a zero line, the scale.

    Parameters
    ----------
    surface : pygame.Surface
        Where to draw.
    rect : pygame.Rect
        The chart's place (cleared first).
    recorder : sim.Recorder
        The running simulation's recorder.
    seconds : float, optional
        The time shown, s.
    names : sequence of str, optional
        Legend names (the recorder's ``dof_names`` by default).

    Returns
    -------
    float
        The half height of the vertical scale, rad (the largest error shown, at least 0.05).

    Examples
    --------
    >>> import os; _ = os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")
    >>> import pygame; pygame.font.init()
    >>> from sim import run
    >>> from sim.roger import RogerScene
    >>> scene = RogerScene(ball=(0.8, 0.5))
    >>> rec = run(scene, scene.default_controller(), 0.2, control_period=5)
    >>> surface = pygame.Surface((300, 200))
    >>> draw_error_chart(surface, pygame.Rect(0, 0, 300, 200), rec) > 0.05
    True
    """
    import pygame

    surface.fill((255, 255, 255), rect)
    pygame.draw.rect(surface, (160, 160, 160), rect, 1)
    samples = recent_errors(recorder, seconds, points=max(10, rect.width))
    scale = max([0.05] + [abs(e) for _, errors in samples for e in errors])
    names = tuple(names or recorder.dof_names)
    font = pygame.font.Font(None, 16) if pygame.font.get_init() else None
    legend = font.get_linesize() * ((len(names) + 2) // 3) if font else 0
    plot = pygame.Rect(rect.x + 2, rect.y + 16, rect.width - 4, max(10, rect.height - 20 - legend))
    zero = plot.centery
    pygame.draw.line(surface, (200, 200, 200), (plot.x, zero), (plot.right, zero), 1)
    if font:
        surface.blit(font.render(f"joint errors, +-{scale:.2g} rad, last {seconds:g} s", True, (0, 0, 0)),
                     (rect.x + 4, rect.y + 3))
    if len(samples) >= 2:
        t_end = samples[-1][0]
        for j in range(len(samples[0][1])):
            points = [(plot.right - (t_end - t) / seconds * plot.width, zero - errors[j] / scale * plot.height / 2)
                      for t, errors in samples]
            pygame.draw.lines(surface, CHART_COLOURS[j % len(CHART_COLOURS)], False, points, 1)
    if font:
        y0 = plot.bottom + 2
        for k, name in enumerate(names):
            x = rect.x + 4 + (k % 3) * (rect.width // 3)
            y = y0 + (k // 3) * font.get_linesize()
            surface.blit(font.render(name, True, CHART_COLOURS[k % len(CHART_COLOURS)]), (x, y))
    return scale
