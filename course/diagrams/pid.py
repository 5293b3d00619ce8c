"""Diagram of chapter 7: the PID loop around the arm with a torque limit and the anti-windup path.

Drawn with matplotlib patches; the function returns a :class:`matplotlib.figure.Figure`.
"""
from __future__ import annotations

import matplotlib.patches as mpatches
import matplotlib.pyplot as plt
import numpy as np

__all__ = ["pid_loop"]


def _box(ax, x, y, text, w=1.5, h=0.8, color="#e8f0fa", fontsize=10):
    ax.add_patch(mpatches.FancyBboxPatch((x - w / 2, y - h / 2), w, h, boxstyle="round,pad=0.04",
                                         fc=color, ec="k", lw=1.0))
    ax.text(x, y, text, ha="center", va="center", fontsize=fontsize)


def _arrow(ax, points, text=None, where=0, offset=(0.0, 0.1), color="k", fontsize=10):
    points = np.asarray(points, float)
    ax.plot(points[:-1, 0], points[:-1, 1], color=color, lw=1.1)
    ax.annotate("", xy=points[-1], xytext=points[-2],
                arrowprops=dict(arrowstyle="-|>", color=color, lw=1.1, shrinkA=0, shrinkB=0))
    if text:
        mid = 0.5 * (points[where] + points[where + 1])
        ax.text(mid[0] + offset[0], mid[1] + offset[1], text, ha="center", va="bottom", fontsize=fontsize,
                color=color)


def _sum(ax, x, y, signs, r=0.22):
    ax.add_patch(mpatches.Circle((x, y), r, fc="w", ec="k", lw=1.0))
    ax.text(x, y, r"$\Sigma$", ha="center", va="center", fontsize=9)
    for (dx, dy), s in signs:
        ax.text(x + dx, y + dy, s, ha="center", va="center", fontsize=10)


def pid_loop(anti_windup="back-calculation"):
    """The loop of chapter 7: P, I and filtered D terms, a torque limit, the arm with its load and disturbance.

    Parameters
    ----------
    anti_windup : {"back-calculation", "clamping", "none"}, optional
        Which anti-windup path to draw: the tracking path ``(u - v)/T_t`` into the integrator, a switch
        that stops integrating while saturated, or none.

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> fig = pid_loop()
    >>> "anti-windup" in " ".join(t.get_text() for t in fig.axes[0].texts)
    True
    """
    if anti_windup not in ("back-calculation", "clamping", "none"):
        raise ValueError(f"anti_windup must be 'back-calculation', 'clamping' or 'none', got {anti_windup!r}")
    fig, ax = plt.subplots(figsize=(11, 5.8))
    ys, yi, yd = 3.2, 2.0, 0.8                      # rows of the P, I and D terms
    # reference and error
    _arrow(ax, [(-0.4, yi), (0.78, yi)], r"$r$", offset=(-0.3, 0.1))
    _sum(ax, 1.0, yi, [((-0.3, 0.25), "+"), ((0.25, -0.35), "−")])
    _arrow(ax, [(1.22, yi), (1.8, yi)], r"$e$", offset=(0.0, 0.08))
    ax.plot([1.8, 1.8], [ys, yi], color="k", lw=1.1)
    _arrow(ax, [(1.8, ys), (2.6, ys)])
    _box(ax, 3.35, ys, r"$K_p$")
    _arrow(ax, [(1.8, yi), (2.6, yi)])
    _box(ax, 3.35, yi, r"$K_i$")
    _sum(ax, 4.6, yi, [((-0.3, 0.25), "+"), ((0.0, -0.38), "+")])
    _arrow(ax, [(4.1, yi), (4.38, yi)])
    _arrow(ax, [(4.82, yi), (5.2, yi)])
    _box(ax, 5.75, yi, r"$1/s$", w=0.9, color="#fdf2d0")
    # derivative on the measurement, through its filter
    _box(ax, 3.35, yd, r"$-\dfrac{K_d\,s}{T_f\,s + 1}$", w=1.9, h=1.0)
    # controller output sum, limit and plant
    _sum(ax, 7.0, yi, [((-0.3, 0.3), "+"), ((-0.33, -0.06), "+"), ((-0.3, -0.32), "+")])
    _arrow(ax, [(4.1, ys), (7.0, ys), (7.0, yi + 0.22)])
    _arrow(ax, [(6.2, yi), (6.78, yi)])
    _arrow(ax, [(4.3, yd), (7.0, yd), (7.0, yi - 0.22)])
    _arrow(ax, [(7.22, yi), (7.9, yi)], r"$v$", offset=(0.0, 0.08))
    _box(ax, 8.45, yi, "", w=1.1, color="#f6dede")
    xs = np.array([-0.35, -0.15, 0.15, 0.35]) + 8.45
    ax.plot(xs, yi + np.array([-0.25, -0.25, 0.25, 0.25]), color="k", lw=1.3)
    ax.text(8.45, yi + 0.5, r"limit $\pm u_{max}$", ha="center", va="bottom", fontsize=9)
    _sum(ax, 9.9, yi, [((-0.3, 0.25), "+"), ((0.0, 0.38), "+")])
    _arrow(ax, [(9.0, yi), (9.68, yi)], r"$u$", offset=(0.0, 0.08))
    _arrow(ax, [(9.9, ys + 0.4), (9.9, yi + 0.22)], r"disturbance $\tau_d$", offset=(0.0, 0.12))
    _box(ax, 11.35, yi, "arm + load\n" r"$J\ddot\theta + B\dot\theta + mgl\,\sin\theta$", w=2.3, h=1.0,
         color="#e4f3e4", fontsize=9)
    _arrow(ax, [(10.12, yi), (10.2, yi)])
    _arrow(ax, [(12.5, yi), (13.2, yi)], r"$\theta$", offset=(0.1, 0.08))
    # measurement back to the comparator and to the derivative
    yb = -1.45                                      # the measurement runs back below everything
    ax.plot([12.85, 12.85, 1.0], [yi, yb, yb], color="k", lw=1.1)
    _arrow(ax, [(1.0, yb), (1.0, yi - 0.22)])
    ax.plot([2.0, 2.0], [yb, yd], color="k", lw=1.1)
    _arrow(ax, [(2.0, yd), (2.4, yd)])
    # the anti-windup path
    aw = "C3"
    if anti_windup == "back-calculation":
        ax.plot([7.55, 7.55], [yi, 0.25], color=aw, lw=1.1, ls="--")
        ax.plot([9.3, 9.3], [yi, 0.25], color=aw, lw=1.1, ls="--")
        _sum(ax, 8.45, 0.25, [((0.3, 0.3), "+"), ((-0.3, 0.3), "−")])
        _arrow(ax, [(9.3, 0.25), (8.67, 0.25)], color=aw)
        _arrow(ax, [(7.55, 0.25), (8.23, 0.25)], color=aw)
        ax.plot([8.45, 8.45], [0.03, -0.55], color=aw, lw=1.1, ls="--")
        _box(ax, 6.6, -0.55, r"$1/T_t$", w=0.8, h=0.6, color="#fbe4e4")
        _arrow(ax, [(8.45, -0.55), (7.0, -0.55)], color=aw)
        _arrow(ax, [(6.2, -0.55), (4.6, -0.55), (4.6, yi - 0.22)], r"anti-windup: $(u - v)/T_t$",
               where=0, offset=(0.0, 0.06), color=aw, fontsize=9)
    elif anti_windup == "clamping":
        ax.plot([8.45, 8.45, 5.75, 5.75], [yi - 0.4, -0.55, -0.55, yi - 0.4], color=aw, lw=1.1, ls="--")
        ax.text(7.1, -0.5, "anti-windup: stop integrating while the limit holds", ha="center", va="bottom",
                fontsize=9, color=aw)
    else:
        ax.text(6.6, -0.5, "no anti-windup: the integrator winds up while the limit holds", ha="center",
                va="bottom", fontsize=9, color=aw)
    ax.text(3.35, ys + 0.55, "proportional", ha="center", fontsize=8, color="0.35")
    ax.text(4.95, yi + 0.5, "integral", ha="center", fontsize=8, color="0.35")
    ax.text(3.7, yd - 0.78, "derivative of the measurement, filtered", ha="center", fontsize=8, color="0.35")
    ax.set_xlim(-0.6, 13.5)
    ax.set_ylim(-1.7, 4.1)
    ax.set_aspect("equal")
    ax.axis("off")
    ax.set_title(f"PID loop with a torque limit and {anti_windup} anti-windup" if anti_windup != "none"
                 else "PID loop with a torque limit, without anti-windup")
    fig.tight_layout()
    return fig
