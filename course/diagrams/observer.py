"""Diagram of chapter 11: the plant, a Luenberger observer that copies it, and state feedback from the estimate."""
from __future__ import annotations

import matplotlib.patches as mpatches

from course.diagrams._blocks import DIGITAL, PLANT, arrow, block, canvas, junction, takeoff

__all__ = ["observer_loop"]


def observer_loop(measured=r"\theta"):
    """Plant, observer and state feedback ``u = -K xhat``: only the output ``y`` leaves the plant.

    The observer runs the model ``A, B`` on the same torque ``u``, compares its predicted output ``C xhat``
    with the measured ``y`` and corrects itself with the gain ``L``; the controller sees the estimate only.

    Parameters
    ----------
    measured : str, optional
        LaTeX name of the measured signal (the motor angle in chapter 11).

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> fig = observer_loop()
    >>> any("L" in t.get_text() for t in fig.axes[0].texts)
    True
    """
    fig, ax = canvas(10.0, 5.2, (-0.4, 11.6), (-0.9, 5.3), "Output feedback: a Luenberger observer and state feedback")
    # plant row
    pl = block(ax, 5.0, 4.3, "plant\n$\\dot x = Ax + Bu$", w=2.6, h=0.95, color=PLANT)
    sensor = block(ax, 8.3, 4.3, f"sensor\n$y = Cx$ (${measured}$)", w=2.4, h=0.95, color=PLANT)
    arrow(ax, [(pl[1], 4.3), (sensor[0], 4.3)], "$x$", offset=(0.0, 0.1))
    arrow(ax, [(sensor[1], 4.3), (10.6, 4.3), (10.6, 2.0), (9.72, 2.0)], "$y$", where=0.0, offset=(0.2, 0.1))
    # observer (a computer box around model copy, output prediction and correction)
    ax.add_patch(mpatches.FancyBboxPatch(
        (2.7, -0.55), 7.6, 3.45, boxstyle="round,pad=0.05", fc=DIGITAL, ec="grey", lw=0.8, ls="--", alpha=0.6))
    ax.text(10.2, -0.45, "observer (on the computer)", fontsize=9, color="grey", ha="right", va="bottom")
    model = block(ax, 5.0, 1.2, "model\n$\\dot{\\hat x} = A\\hat x + Bu + L\\,(y - C\\hat x)$", w=3.6, h=0.95)
    r = junction(ax, 9.5, 2.0, signs=("", "-"))
    ax.text(9.5 + 0.3, 2.0 + 0.3, "+", fontsize=11)
    pred = block(ax, 8.3, 0.2, "$C$", w=0.9, h=0.6)
    gain = block(ax, 7.6, 2.0, "$L$", w=0.9, h=0.6)
    arrow(ax, [(9.5 - r, 2.0), (gain[1], 2.0)], "$y - C\\hat x$", offset=(0.1, 0.12))
    arrow(ax, [(gain[0], 2.0), (6.2, 2.0), (6.2, model[3])], "correction", where=0.0, offset=(0.0, 0.1), fontsize=9)
    takeoff(ax, 7.1, 1.2)
    arrow(ax, [(model[1], 1.2), (7.1, 1.2), (7.1, 0.2), (pred[0], 0.2)], None)
    arrow(ax, [(pred[1], 0.2), (9.5, 0.2), (9.5, 2.0 - r)], "$C\\hat x$", where=0.0, offset=(0.3, -0.35))
    # controller: estimate -> gain -> torque, and the torque to the plant and the model
    ctrl = block(ax, 1.2, 2.5, "$-K$", w=1.0, h=0.7)
    arrow(ax, [(model[0], 1.2), (1.2, 1.2), (1.2, ctrl[2])], "$\\hat x$", where=0.0, offset=(0.0, 0.1))
    takeoff(ax, 2.2, 4.3)
    arrow(ax, [(1.2, ctrl[3]), (1.2, 4.3), (pl[0], 4.3)], "$u$", where=1.0, offset=(0.0, 0.1))
    arrow(ax, [(2.2, 4.3), (2.2, 3.3), (4.0, 3.3), (4.0, model[3])], None)
    ax.text(4.1, 3.05, "$u$ to the model", fontsize=9)
    return fig
