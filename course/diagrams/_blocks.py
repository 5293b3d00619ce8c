"""Drawing primitives shared by the block diagrams: blocks, summing junctions, signal arrows, take-off dots."""
from __future__ import annotations

import matplotlib.patches as mpatches
import matplotlib.pyplot as plt
import numpy as np

BLOCK = "#e8f0fa"      # fill of an ordinary block
PLANT = "#f4e3c1"      # fill of the physical plant
DIGITAL = "#fde9d9"    # fill of what runs on the computer


def canvas(width, height, xlim, ylim, title):
    """A blank figure with one axis-free panel; returns ``(fig, ax)``."""
    fig, ax = plt.subplots(figsize=(width, height))
    ax.set_xlim(*xlim)
    ax.set_ylim(*ylim)
    ax.set_aspect("equal")
    ax.axis("off")
    ax.set_title(title)
    return fig, ax


def block(ax, x, y, text, w=1.6, h=0.8, color=BLOCK, fontsize=10):
    """A labelled block centred at ``(x, y)``; returns its edges ``(left, right, bottom, top)``."""
    ax.add_patch(mpatches.FancyBboxPatch((x - w / 2, y - h / 2), w, h, boxstyle="round,pad=0.03",
                                         fc=color, ec="k", lw=1.0))
    ax.text(x, y, text, ha="center", va="center", fontsize=fontsize)
    return x - w / 2, x + w / 2, y - h / 2, y + h / 2


def junction(ax, x, y, signs=("+", "-"), r=0.22):
    """A summing junction at ``(x, y)``: ``signs[0]`` by the input from the left, ``signs[1]`` by the one from below.

    Returns the junction's radius, so arrows can stop at its edge.
    """
    ax.add_patch(mpatches.Circle((x, y), r, fc="w", ec="k", lw=1.0))
    ax.plot([x - 0.7 * r, x + 0.7 * r], [y, y], "k-", lw=0.8)
    ax.plot([x, x], [y - 0.7 * r, y + 0.7 * r], "k-", lw=0.8)
    if len(signs) > 0:
        ax.text(x - 1.6 * r, y + 0.55 * r, signs[0], ha="center", va="bottom", fontsize=11)
    if len(signs) > 1:
        ax.text(x + 0.65 * r, y - 1.5 * r, f"${signs[1]}$", ha="left", va="center", fontsize=12)
    return r


def arrow(ax, points, text=None, where=0.5, offset=(0.0, 0.1), fontsize=11, color="k", va="bottom"):
    """A signal: a polyline with an arrow head at its last point, labelled near one of its segments."""
    points = np.asarray(points, float)
    ax.plot(points[:-1, 0], points[:-1, 1], color=color, lw=1.1)
    ax.annotate("", xy=points[-1], xytext=points[-2],
                arrowprops=dict(arrowstyle="-|>", color=color, lw=1.1, shrinkA=0, shrinkB=0))
    if text:
        seg = min(int(where * (len(points) - 1)), len(points) - 2)
        mid = 0.5 * (points[seg] + points[seg + 1])
        ax.text(mid[0] + offset[0], mid[1] + offset[1], text, ha="center", va=va, fontsize=fontsize, color=color)


def takeoff(ax, x, y):
    """A take-off point: the dot where a signal branches."""
    ax.plot([x], [y], "ko", ms=4)
