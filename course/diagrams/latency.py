"""Diagrams of chapter 4: the arm's loop with a pure delay, and the sampled loop (sampler, computation delay, hold)."""
from __future__ import annotations

import matplotlib.patches as mpatches

from ._blocks import DIGITAL, PLANT, arrow, block, canvas, junction, takeoff

__all__ = ["delayed_loop", "sampled_loop"]


def delayed_loop():
    """The arm's position loop with the command delayed by ``t0`` before it reaches the motor.

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> delayed_loop().axes[0].get_title()
    'The arm loop with a pure delay: L(s) = K exp(-s t0) / (s (s + a))'
    """
    fig, ax = canvas(9.0, 3.2, (-0.3, 12.3), (-2.6, 1.5),
                     "The arm loop with a pure delay: L(s) = K exp(-s t0) / (s (s + a))")
    y, yb = 0.0, -1.8
    r = junction(ax, 1.4, y)
    delay = block(ax, 4.2, y, r"$e^{-s t_0}$", w=1.6, h=0.9, color=DIGITAL, fontsize=12)
    plant = block(ax, 7.7, y, r"$\dfrac{K}{s\,(s + a)}$", w=2.2, h=1.1, color=PLANT, fontsize=12)
    arrow(ax, [(0.0, y), (1.4 - r, y)], r"$\theta_{ref}$")
    arrow(ax, [(1.4 + r, y), (delay[0], y)], "$e(t)$")
    arrow(ax, [(delay[1], y), (plant[0], y)], r"$e(t - t_0)$")
    arrow(ax, [(plant[1], y), (11.8, y)], r"$\theta$", where=0.8)
    takeoff(ax, 10.4, y)
    arrow(ax, [(10.4, y), (10.4, yb), (1.4, yb), (1.4, y - r)])
    ax.text(4.2, y + 0.6, "latency: the command arrives $t_0$ late", ha="center", fontsize=8, color="0.3")
    ax.text(7.7, y + 0.7, "amplifier and arm", ha="center", fontsize=8, color="0.3")
    ax.text(5.9, yb - 0.1, "position sensor (unity feedback)", ha="center", va="top", fontsize=8, color="0.3")
    fig.tight_layout()
    return fig


def sampled_loop(d="d"):
    """The digital loop of chapter 4, section 6: sample every T, compute for d periods, hold, drive the arm.

    Parameters
    ----------
    d : int or str, optional
        The computation delay in whole periods, printed in the delay block.

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> sampled_loop(2).axes[0].get_title()
    'The sampled loop: sampler, computation delay, zero-order hold, arm'
    """
    fig, ax = canvas(11.0, 3.9, (-0.3, 15.8), (-3.0, 2.4),
                     "The sampled loop: sampler, computation delay, zero-order hold, arm")
    y, yb = 0.0, -2.0
    r = junction(ax, 1.3, y)
    arrow(ax, [(0.0, y), (1.3 - r, y)], r"$\theta_{ref}$")
    # the sampler: a switch that closes every T seconds
    ax.plot([1.3 + r, 2.9], [y, y], "k-", lw=1.1)
    ax.plot([2.9, 3.55], [y, y + 0.38], "k-", lw=1.4)
    ax.plot([2.9], [y], "ko", ms=3)
    ax.plot([3.6], [y], "ko", ms=3, mfc="w")
    ax.text(3.25, y - 0.25, "$T$", ha="center", va="top", fontsize=11)
    ax.text(2.1, y + 0.1, "$e(t)$", ha="center", va="bottom", fontsize=11)
    delay = block(ax, 6.0, y, f"$z^{{-{d}}}$", w=1.5, h=0.9, color=DIGITAL, fontsize=13)
    arrow(ax, [(3.65, y), (delay[0], y)], "$e_k$")
    hold = block(ax, 8.9, y, "", w=1.7, h=0.9, color=DIGITAL)
    xs, ys = [8.25, 8.45, 8.45, 8.75, 8.75, 9.05, 9.05, 9.35, 9.35, 9.55], [-0.2, -0.2, 0.05, 0.05, 0.25, 0.25,
                                                                            -0.05, -0.05, 0.15, 0.15]
    ax.plot(xs, ys, color="C3", lw=1.2)
    ax.text(8.9, y - 0.33, "hold", ha="center", va="center", fontsize=8)
    arrow(ax, [(delay[1], y), (hold[0], y)], "$u_k$")
    plant = block(ax, 12.0, y, r"$\dfrac{K}{s\,(s + a)}$", w=2.1, h=1.1, color=PLANT, fontsize=12)
    arrow(ax, [(hold[1], y), (plant[0], y)], "$u(t)$")
    arrow(ax, [(plant[1], y), (15.4, y)], r"$\theta(t)$", where=0.8)
    takeoff(ax, 14.2, y)
    arrow(ax, [(14.2, y), (14.2, yb), (1.3, yb), (1.3, y - r)])
    ax.add_patch(mpatches.FancyBboxPatch((2.6, -0.85), 7.9, 2.2, boxstyle="round,pad=0.05", fc="none", ec="C3",
                                         ls="--", lw=1.0))
    ax.text(6.55, 1.45, "the computer: reads every $T$, answers $d$ periods later, holds until the next answer",
            ha="center", va="bottom", fontsize=8.5, color="C3")
    ax.text(6.0, -0.65, "computation", ha="center", va="top", fontsize=8, color="0.3")
    ax.text(8.9, -0.65, "zero-order", ha="center", va="top", fontsize=8, color="0.3")
    ax.text(12.0, 0.75, "amplifier and arm", ha="center", fontsize=8, color="0.3")
    ax.text(7.7, yb - 0.1, "continuous position measurement, sampled with the error", ha="center", va="top",
            fontsize=8, color="0.3")
    ax.text(7.7, -2.85, r"seen at the instants $kT$: loop $z^{-d}\,G(z)$, "
            r"$G(z) = (1 - z^{-1})\,\mathcal{Z}\{G(s)/s\}$", ha="center", va="bottom", fontsize=10)
    fig.tight_layout()
    return fig
