"""Diagram of chapters 9 and 10: the two-mass flexible joint (motor, spring, link), drawn with matplotlib patches."""
from __future__ import annotations

import matplotlib.patches as mpatches
import matplotlib.pyplot as plt
import numpy as np

__all__ = ["two_mass_joint"]


def _spring(ax, x0, x1, y, turns=6, amplitude=0.18):
    """A zig-zag spring from (x0, y) to (x1, y)."""
    lead = 0.15 * (x1 - x0)
    xs = np.linspace(x0 + lead, x1 - lead, 2 * turns + 1)
    ys = y + amplitude * np.array([0.0] + [(-1) ** i for i in range(2 * turns - 1)] + [0.0])
    ax.plot(np.concatenate([[x0], xs, [x1]]), np.concatenate([[y], ys, [y]]), "k-", lw=1.2)


def _damper(ax, x_wall, x_mass, y):
    """A dashpot from a wall at x_wall to a mass edge at x_mass, at height y."""
    mid = 0.5 * (x_wall + x_mass)
    ax.plot([x_wall, mid - 0.15], [y, y], "k-", lw=1.2)
    ax.plot([mid - 0.15, mid - 0.15], [y - 0.13, y + 0.13], "k-", lw=1.2)
    ax.plot([mid - 0.3, mid + 0.15, mid + 0.15, mid - 0.3], [y - 0.18, y - 0.18, y + 0.18, y + 0.18], "k-", lw=1.2)
    ax.plot([mid + 0.15, x_mass], [y, y], "k-", lw=1.2)


def two_mass_joint(values=None):
    """The flexible joint as two inertias and a spring: the motor torque acts on the motor side only.

    Drawn as its translational analogue (carts for the inertias), with the state ``x = [q, q', theta, theta']``.

    Parameters
    ----------
    values : dict, optional
        Parameter values to print under the symbols, e.g. ``{"m": 4e-7, "b": 2e-3, "k": 0.605}``.

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> fig = two_mass_joint({"k": 0.605})
    >>> fig.axes[0].get_title()
    'Flexible joint: motor (b) and link (m) coupled by a torsion spring (k)'
    """
    values = values or {}

    def label(sym, name):
        return f"${sym}$" + (f" = {values[name]:g}" if name in values else "")

    fig, ax = plt.subplots(figsize=(9, 3.6))
    ax.add_patch(mpatches.Rectangle((0.0, 0.0), 0.25, 2.6, hatch="///", fc="w", ec="k"))       # left wall
    ax.add_patch(mpatches.Rectangle((9.0, 0.0), 0.25, 2.6, hatch="///", fc="w", ec="k"))       # right wall
    ax.plot([0.25, 9.0], [0.0, 0.0], "k-", lw=1.0)
    motor = mpatches.Rectangle((2.2, 0.35), 1.9, 1.7, fc="#f4e3c1", ec="k", lw=1.2)
    link = mpatches.Rectangle((6.0, 0.35), 0.9, 0.9, fc="#dce8f5", ec="k", lw=1.2)
    ax.add_patch(motor)
    ax.add_patch(link)
    ax.text(3.15, 1.45, "motor\n" + label("b", "b"), ha="center", va="center", fontsize=10)
    ax.text(6.45, 0.8, "link\n" + label("m", "m"), ha="center", va="center", fontsize=8)
    _damper(ax, 0.25, 2.2, 1.2)
    ax.text(1.2, 1.55, label(r"d_\theta", "d_theta"), ha="center", fontsize=9)
    _spring(ax, 4.1, 6.0, 0.8)
    ax.text(5.05, 1.15, label("k", "k") + "\n" r"torque $k(\theta - q)$", ha="center", fontsize=9)
    _damper(ax, 9.0, 6.9, 0.8)
    ax.text(7.95, 1.15, label("d_q", "d_q"), ha="center", fontsize=9)
    for x, sym, top in ((3.15, r"\theta", 2.45), (6.45, "q", 1.65)):
        ax.annotate("", xy=(x + 0.6, top), xytext=(x, top), arrowprops=dict(arrowstyle="->", lw=1.0))
        ax.plot([x, x], [top - 0.15, top + 0.15], "k-", lw=0.8)
        ax.text(x + 0.3, top + 0.1, f"${sym}$", ha="center", va="bottom", fontsize=10)
    ax.annotate("", xy=(2.2, 0.6), xytext=(1.2, 0.6), arrowprops=dict(arrowstyle="-|>", lw=1.6, color="C3"))
    ax.text(1.1, 0.3, "motor torque $u$", color="C3", fontsize=9, ha="center")
    for cx in (2.6, 3.7):
        ax.add_patch(mpatches.Circle((cx, 0.18), 0.17, fc="w", ec="k"))
    for cx in (6.2, 6.7):
        ax.add_patch(mpatches.Circle((cx, 0.18), 0.15, fc="w", ec="k"))
    ax.text(4.6, -0.45, r"$m\ddot q = -d_q\dot q + k(\theta - q)$,   $b\ddot\theta = -d_\theta\dot\theta - "
            r"k(\theta - q) + u$", ha="center", va="top", fontsize=10)
    ax.set_xlim(-0.2, 9.5)
    ax.set_ylim(-0.95, 3.0)
    ax.set_aspect("equal")
    ax.axis("off")
    ax.set_title("Flexible joint: motor (b) and link (m) coupled by a torsion spring (k)")
    fig.tight_layout()
    return fig
