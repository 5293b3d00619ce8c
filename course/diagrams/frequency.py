"""Diagram of chapter 5: the feedback loop with a disturbance and sensor noise, drawn with matplotlib patches."""
from __future__ import annotations

import matplotlib.patches as mpatches
import matplotlib.pyplot as plt
import numpy as np

__all__ = ["loop_with_disturbance_and_noise"]


def _box(ax, x, y, text, w=1.6, h=0.8, color="#e8f0fa"):
    ax.add_patch(mpatches.FancyBboxPatch((x - w / 2, y - h / 2), w, h, boxstyle="round,pad=0.04",
                                         fc=color, ec="k", lw=1.0))
    ax.text(x, y, text, ha="center", va="center", fontsize=10)
    return x - w / 2, x + w / 2, y - h / 2, y + h / 2


def _sum(ax, x, y, r=0.2, signs=()):
    """A summing junction; ``signs`` are (text, dx, dy) placed beside it."""
    ax.add_patch(mpatches.Circle((x, y), r, fc="w", ec="k", lw=1.0))
    for text, dx, dy in signs:
        ax.text(x + dx, y + dy, text, ha="center", va="center", fontsize=11)
    return r


def _arrow(ax, points, text=None, where=0, offset=(0.0, 0.12), color="k"):
    points = np.asarray(points, float)
    ax.plot(points[:-1, 0], points[:-1, 1], color=color, lw=1.1)
    ax.annotate("", xy=points[-1], xytext=points[-2],
                arrowprops=dict(arrowstyle="-|>", color=color, lw=1.1, shrinkA=0, shrinkB=0))
    if text:
        seg = min(where, len(points) - 2)
        mid = 0.5 * (points[seg] + points[seg + 1])
        ax.text(mid[0] + offset[0], mid[1] + offset[1], text, ha="center", va="bottom", fontsize=10, color=color)


def loop_with_disturbance_and_noise(controller="C(s)", plant="P(s)", delay=True):
    """The loop of chapter 5: reference ``r``, output disturbance ``d``, sensor noise ``n``.

    The caption under the picture lists what reaches the output: ``y = T r + S d - T n``, with
    ``L = C P`` (times ``e^{-s t_0}`` when ``delay``), ``S = 1/(1 + L)`` and ``T = L/(1 + L)``.

    Parameters
    ----------
    controller, plant : str, optional
        Text of the two blocks (mathtext allowed).
    delay : bool, optional
        Draw the computation delay ``e^{-s t_0}`` between controller and plant.

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> fig = loop_with_disturbance_and_noise()
    >>> fig.axes[0].get_title()
    'The loop with a disturbance d at the output and noise n on the sensor'
    """
    fig, ax = plt.subplots(figsize=(10, 3.8))
    y0 = 2.0
    r = _sum(ax, 1.2, y0, signs=(("+", -0.35, 0.25), ("−", 0.25, -0.38)))
    c = _box(ax, 3.0, y0, f"${controller}$" if "$" not in controller else controller)
    x_plant = 7.0 if delay else 5.4
    if delay:
        dl = _box(ax, 5.0, y0, "$e^{-s t_0}$\ncomputation\ndelay", w=1.5, h=1.0, color="#fde9d9")
    p = _box(ax, x_plant, y0, f"${plant}$" if "$" not in plant else plant)
    xd = p[1] + 1.0
    _sum(ax, xd, y0, signs=(("+", -0.35, 0.25), ("+", 0.25, 0.38)))
    x_end = xd + 1.8
    _arrow(ax, [(0.0, y0), (1.2 - r, y0)], "$r$")
    _arrow(ax, [(1.2 + r, y0), (c[0], y0)], "$e$")
    if delay:
        _arrow(ax, [(c[1], y0), (dl[0], y0)], "$u$")
        _arrow(ax, [(dl[1], y0), (p[0], y0)])
    else:
        _arrow(ax, [(c[1], y0), (p[0], y0)], "$u$")
    _arrow(ax, [(p[1], y0), (xd - r, y0)])
    _arrow(ax, [(xd, y0 + 1.3), (xd, y0 + r)], color="C3")
    ax.text(xd + 0.1, y0 + 1.35, "disturbance $d$", color="C3", fontsize=10, ha="left", va="bottom")
    _arrow(ax, [(xd + r, y0), (x_end, y0)], "$y$", offset=(0.3, 0.12))
    # feedback path through the sensor junction, where noise enters
    yb = 0.55
    xn = 0.5 * (1.2 + xd)
    ax.plot([x_end - 0.6, x_end - 0.6, xn + r], [y0, yb, yb], "k-", lw=1.1)
    ax.annotate("", xy=(xn + r, yb), xytext=(xn + r + 0.3, yb),
                arrowprops=dict(arrowstyle="-|>", lw=1.1, shrinkA=0, shrinkB=0))
    _sum(ax, xn, yb, signs=(("+", 0.35, 0.25), ("+", 0.25, -0.38)))
    _arrow(ax, [(xn, yb - 1.0), (xn, yb - r)], color="C0")
    ax.text(xn + 0.1, yb - 1.05, "sensor noise $n$", color="C0", fontsize=10, ha="left", va="bottom")
    _arrow(ax, [(xn - r, yb), (1.2, yb), (1.2, y0 - r)], "$y + n$", offset=(1.2, 0.05))
    ax.text(0.0, 3.85, r"$y = T\,r + S\,d - T\,n$" "\n"
            r"$L = C\,P$" + (r"$\,e^{-s t_0}$" if delay else "") + r",  $S = \frac{1}{1 + L}$,  $T = \frac{L}{1 + L}$",
            ha="left", va="top", fontsize=10)
    ax.set_xlim(-0.2, x_end + 0.2)
    ax.set_ylim(-0.7, 3.9)
    ax.axis("off")
    ax.set_title("The loop with a disturbance d at the output and noise n on the sensor")
    fig.tight_layout()
    return fig
