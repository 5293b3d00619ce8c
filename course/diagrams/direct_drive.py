"""Diagram of chapter 2: the direct-drive arm in its position loop (amplifier, rotor and link, position sensor)."""
from __future__ import annotations

import matplotlib.patches as mpatches
import numpy as np

from ._blocks import PLANT, arrow, block, canvas, junction, takeoff

__all__ = ["arm_loop"]


def arm_loop(values=None):
    """The direct-drive arm of chapter 2: an amplifier turns the angle error into torque on a rotor and link.

    Parameters
    ----------
    values : dict, optional
        Values to print beside the symbols, e.g. ``{"A": 2.0, "J": 0.5, "B": 0.6}`` (SI units).

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> fig = arm_loop({"A": 2.0})
    >>> fig.axes[0].get_title()
    'The direct-drive arm in a position loop'
    """
    values = values or {}

    def label(sym, name, unit):
        return f"${sym}$" + (f" = {values[name]:g} {unit}" if name in values else "")

    fig, ax = canvas(10.0, 4.4, (-0.3, 13.6), (-3.3, 2.9), "The direct-drive arm in a position loop")
    y, yb = 0.0, -2.3
    r = junction(ax, 1.5, y)
    gain = f"\n$A$ = {values['A']:g} N m/rad" if "A" in values else ""
    amp = block(ax, 4.2, y, "amplifier\n" r"$\tau = A\,e$" + gain, w=2.4, h=1.2)
    arrow(ax, [(0.0, y), (1.5 - r, y)], r"$\theta_{ref}$")
    arrow(ax, [(1.5 + r, y), (amp[0], y)], "$e$")
    # the plant: a rotor with a link bolted on, and a viscous load
    ax.add_patch(mpatches.FancyBboxPatch((6.4, -1.3), 3.8, 3.9, boxstyle="round,pad=0.05", fc=PLANT, ec="k",
                                         lw=1.0, alpha=0.55))
    centre = np.array([7.7, 0.2])
    ax.add_patch(mpatches.Circle(centre, 0.6, fc="#cfcfcf", ec="k", lw=1.0))
    ax.add_patch(mpatches.Circle(centre, 0.08, fc="k"))
    q = np.deg2rad(35)
    tip = centre + 2.1 * np.array([np.cos(q), np.sin(q)])
    ax.plot([centre[0], tip[0]], [centre[1], tip[1]], color="0.25", lw=6, solid_capstyle="round")
    ax.plot([centre[0], centre[0] + 1.4], [centre[1], centre[1]], "k--", lw=0.7)
    ax.add_patch(mpatches.Arc(centre, 2.2, 2.2, theta1=0, theta2=35, lw=1.0))
    ax.text(centre[0] + 1.2, centre[1] + 0.3, r"$\theta_{act}$", fontsize=10)
    ax.annotate("", xy=(centre[0] - 0.35, centre[1] + 0.85), xytext=(centre[0] + 0.35, centre[1] + 0.85),
                arrowprops=dict(arrowstyle="->", connectionstyle="arc3,rad=0.45", lw=1.0, color="C3"))
    ax.text(centre[0] - 0.9, centre[1] + 0.9, r"$\tau$", color="C3", fontsize=11)
    ax.text(8.3, -0.75, "rotor + link " + label("J", "J", "kg m²") + "\nviscous load "
            + label("B", "B", "N m s/rad"), ha="center", va="center", fontsize=8)
    ax.text(8.3, 2.3, r"$J\ddot\theta_{act} + B\dot\theta_{act} = \tau$", ha="center", fontsize=10)
    arrow(ax, [(amp[1], y), (6.45, y)], r"$\tau$")
    arrow(ax, [(10.25, y), (13.2, y)], r"$\theta_{act}$", where=0.8)
    takeoff(ax, 11.8, y)
    sensor = block(ax, 6.6, yb, "position sensor (encoder)\n$H = 1$", w=3.2, h=0.9)
    arrow(ax, [(11.8, y), (11.8, yb), (sensor[1], yb)])
    arrow(ax, [(sensor[0], yb), (1.5, yb), (1.5, y - r)], r"$\theta_{act}$", where=0.0, offset=(0.0, 0.08))
    ax.text(1.5, -3.0, r"$e = \theta_{ref} - \theta_{act}$", ha="center", fontsize=9)
    fig.tight_layout()
    return fig
