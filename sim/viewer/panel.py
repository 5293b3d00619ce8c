"""The panel beside the world: Roger's two eye images as strips, phase and arm, estimate, force, gains."""
from __future__ import annotations

__all__ = ["STRIP_COLOURS", "draw_eye_strip", "panel_lines", "draw_panel", "draw_text_lines"]

#: Colour of each eye-image label: background, ball (red), hand (blue), as in the original simulator.
STRIP_COLOURS = {0: (235, 235, 235), 1: (220, 30, 30), 2: (65, 105, 225)}
_INK, _MESSAGE = (0, 0, 0), (190, 60, 0)


def draw_eye_strip(surface, rect, image):
    """Draw one eye image as a strip of coloured pixels filling ``rect``.

    Pixel 127 (the ray farthest counter-clockwise, on Roger's left) is drawn at the strip's left
    end, so a strip reads like the view of an observer standing behind Roger's eye.

    Parameters
    ----------
    surface : pygame.Surface
        Where to draw.
    rect : pygame.Rect
        The strip's place; each image pixel gets ``rect.width / len(image)`` screen pixels.
    image : sequence of int
        Labels 0 (background), 1 (ball), 2 (hand).

    Returns
    -------
    None

    Examples
    --------
    >>> import os; _ = os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")
    >>> import pygame
    >>> surface = pygame.Surface((256, 10))
    >>> draw_eye_strip(surface, pygame.Rect(0, 0, 256, 10), [0] * 64 + [1] * 64)
    >>> surface.get_at((10, 5))[:3], surface.get_at((250, 5))[:3]
    ((220, 30, 30), (235, 235, 235))
    """
    import pygame

    n = len(image)
    for i, label in enumerate(image):
        k = n - 1 - i                    # pixel i at position k from the left end
        x0 = rect.x + (k * rect.width) // n
        x1 = rect.x + ((k + 1) * rect.width) // n
        surface.fill(STRIP_COLOURS.get(int(label), (90, 90, 90)), pygame.Rect(x0, rect.y, x1 - x0, rect.height))
    pygame.draw.line(surface, _INK, (rect.centerx, rect.y - 2), (rect.centerx, rect.bottom + 1), 1)


def _pair(pair, unit, digits=2):
    return "-" if pair is None else f"({pair[0]:.{digits}f}, {pair[1]:.{digits}f}) {unit}"


def panel_lines(state, tuning=None, paused=False):
    """The panel's text, one line per entry, from a bench state.

    Parameters
    ----------
    state : sim.bench.BenchState
        What to show.
    tuning : str, optional
        The part (``"arm"`` or ``"eye"``) whose gains the arrow keys change; it is marked.
    paused : bool, optional
        The simulation is paused.

    Returns
    -------
    list of str

    Examples
    --------
    >>> from sim.bench import bench_state
    >>> from sim.roger import RogerScene
    >>> scene = RogerScene(ball=(0.8, 0.5))
    >>> lines = panel_lines(bench_state(scene, scene.default_controller()), tuning="arm")
    >>> lines[1], lines[-1]
    ('phase: look   arm: -', '> arm gains: kp 40 N m/rad, kd 4 N m s/rad')
    """
    lines = [f"t = {state.t:6.2f} s" + ("   (paused)" if paused else "")]
    if state.phase is not None:
        lines.append(f"phase: {state.phase}   arm: {state.arm or '-'}")
    if state.ball is not None or state.estimate is not None:
        lines.append(f"ball {_pair(state.ball, 'm')}")
        error = state.estimate_error
        lines.append(f"estimate {_pair(state.estimate, 'm')}"
                     + ("" if error is None else f", off by {1000 * error:.0f} mm"))
    if state.contact_force is not None:
        left, right = state.contact_force
        lines.append(f"contact force: left {left:.1f} N, right {right:.1f} N")
    for part, (kp, kd) in (state.gains or {}).items():
        mark = "> " if part == tuning else "  "
        lines.append(f"{mark}{part} gains: kp {kp:.3g} N m/rad, kd {kd:.3g} N m s/rad")
    return lines


def draw_text_lines(surface, lines, x, y, width, font, colour=_INK):
    """Draw ``lines`` from ``(x, y)`` down, wrapping words at ``width`` pixels; return the next free ``y``.

    Parameters
    ----------
    surface : pygame.Surface
        Where to draw.
    lines : sequence of str
        The text.
    x, y, width : int
        Top left corner and width of the text block, pixels.
    font : pygame.font.Font
        The font.
    colour : tuple of int, optional
        RGB.

    Returns
    -------
    int
        The row below the last line drawn.

    Examples
    --------
    >>> import os; _ = os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")
    >>> import pygame; pygame.font.init()
    >>> surface = pygame.Surface((60, 200))
    >>> font = pygame.font.Font(None, 18)
    >>> draw_text_lines(surface, ["one two three four"], 0, 0, 60, font) > font.get_linesize()
    True
    """
    step = font.get_linesize()
    for line in lines:
        words, current = line.split(" "), ""
        for word in words:
            trial = word if not current else f"{current} {word}"
            if current and font.size(trial)[0] > width:
                surface.blit(font.render(current, True, colour), (x, y))
                y, current = y + step, "  " + word
            else:
                current = trial
        surface.blit(font.render(current, True, colour), (x, y))
        y += step
    return y


def draw_panel(surface, rect, state, message="", tuning=None, paused=False):
    """Draw the panel: eye strips (when the scene has eyes), the state's lines and the last message.

    Parameters
    ----------
    surface : pygame.Surface
        The window.
    rect : pygame.Rect
        The panel's place; it is cleared first.
    state : sim.bench.BenchState
        What to show.
    message : str, optional
        The answer to the user's last action (why a ball cannot be reached, a refused goal...).
    tuning : str, optional
        The part whose gains the arrow keys change.
    paused : bool, optional
        The simulation is paused.

    Returns
    -------
    dict of str to pygame.Rect
        Where the eye strips (``"left_eye"``, ``"right_eye"``) were drawn, and ``"free"``: the
        rest of the panel below the text (for the error chart).

    Examples
    --------
    >>> import os; _ = os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")
    >>> import pygame; pygame.font.init()
    >>> from sim.bench import bench_state
    >>> from sim.roger import RogerScene
    >>> scene = RogerScene(ball=(0.8, 0.5))
    >>> surface = pygame.Surface((300, 400))
    >>> places = draw_panel(surface, pygame.Rect(0, 0, 300, 400), bench_state(scene, scene.default_controller()))
    >>> strip = places["left_eye"]
    >>> (220, 30, 30) in {tuple(surface.get_at((x, strip.centery))[:3]) for x in range(strip.left, strip.right)}
    True
    """
    import pygame

    surface.fill((250, 250, 245), rect)
    pygame.draw.line(surface, (160, 160, 160), rect.topleft, rect.bottomleft, 1)
    font = pygame.font.Font(None, 18)
    x, y, width = rect.x + 10, rect.y + 8, rect.width - 20
    places = {}
    if state.images is not None:
        step = font.get_linesize()
        for side, image in zip(("left", "right"), state.images):
            surface.blit(font.render(f"{side} eye sees (red: ball, blue: hand)", True, _INK), (x, y))
            strip = pygame.Rect(x, y + step, width, 18)
            draw_eye_strip(surface, strip, image)
            places[f"{side}_eye"] = strip
            y = strip.bottom + 8
    y = draw_text_lines(surface, panel_lines(state, tuning, paused), x, y, width, font)
    if message:
        y = draw_text_lines(surface, [message], x, y + 4, width, font, _MESSAGE)
    places["free"] = pygame.Rect(rect.x + 4, y + 6, rect.width - 8, max(0, rect.bottom - y - 10))
    return places
