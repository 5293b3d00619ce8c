"""Diagrams of chapter 1: the feedback loop, the three reduction rules, and the tachometer loop reduced step by step."""
from __future__ import annotations

import matplotlib.patches as mpatches

from ._blocks import PLANT, arrow, block, canvas, junction, takeoff

__all__ = ["feedback_loop", "reduction_rules", "tachometer_reduction", "REDUCTION_STEPS"]

#: The blocks of the tachometer loop after each reduction step (chapter 1, section 5), as LaTeX.
REDUCTION_STEPS = (
    "the loop as built: amplifier, rotor and integrator, an inner speed loop and an outer position loop",
    r"step 1, feedback rule on the inner loop: $\dfrac{A}{Js + B + A k_v}$",
    r"step 2, series rule with the integrator: $\dfrac{A}{s\,(Js + B + A k_v)}$",
    r"step 3, feedback rule on the outer loop: $\dfrac{A}{Js^2 + (B + A k_v)\,s + A}$",
)


def feedback_loop(forward="G", feedback="H"):
    """The loop of chapter 1: reference, comparator, forward path, output, sensor and feedback signal.

    Parameters
    ----------
    forward, feedback : str, optional
        Labels of the forward and the feedback block (LaTeX without the dollar signs).

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> fig = feedback_loop()
    >>> fig.axes[0].get_title()
    'A feedback loop: C = G E, B = H C, E = R - B'
    """
    fig, ax = canvas(8.5, 3.4, (-0.3, 10.3), (-2.6, 1.4), "A feedback loop: C = G E, B = H C, E = R - B")
    y, yb = 0.0, -1.7
    r = junction(ax, 1.6, y)
    g = block(ax, 4.6, y, f"${forward}$", w=1.8, h=0.9, color=PLANT)
    h = block(ax, 4.6, yb, f"${feedback}$", w=1.8, h=0.8)
    arrow(ax, [(0.0, y), (1.6 - r, y)], "$R$")
    arrow(ax, [(1.6 + r, y), (g[0], y)], "$E$")
    arrow(ax, [(g[1], y), (9.8, y)], "$C$", where=0.8)
    takeoff(ax, 7.6, y)
    arrow(ax, [(7.6, y), (7.6, yb), (h[1], yb)])
    arrow(ax, [(h[0], yb), (1.6, yb), (1.6, y - r)], "$B$", where=0.0, offset=(0.0, 0.08))
    ax.text(4.6, y + 0.6, "controller, amplifier, plant", ha="center", fontsize=9, color="0.3")
    ax.text(4.6, yb - 0.55, "sensor", ha="center", va="top", fontsize=9, color="0.3")
    ax.text(0.7, y - 0.35, "reference", ha="center", va="top", fontsize=8, color="0.3")
    ax.text(3.0, y - 0.35, "error", ha="center", va="top", fontsize=8, color="0.3")
    ax.text(8.9, y - 0.35, "output", ha="center", va="top", fontsize=8, color="0.3")
    ax.text(1.6, -2.35, "comparator", ha="center", va="top", fontsize=8, color="0.3")
    fig.tight_layout()
    return fig


def reduction_rules():
    """The three rules of block-diagram algebra, each drawn as a diagram and the single block it reduces to.

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> len(reduction_rules().axes[0].patches) >= 8
    True
    """
    fig, ax = canvas(9.5, 6.2, (-0.3, 12.3), (-7.4, 1.0), "Three rules reduce every block diagram")
    # series
    a = block(ax, 2.2, 0.0, "$G_1$", w=1.2, h=0.7)
    b = block(ax, 4.6, 0.0, "$G_2$", w=1.2, h=0.7)
    arrow(ax, [(0.4, 0.0), (a[0], 0.0)])
    arrow(ax, [(a[1], 0.0), (b[0], 0.0)])
    arrow(ax, [(b[1], 0.0), (6.6, 0.0)])
    ax.text(0.0, 0.55, "series", fontsize=11, weight="bold")
    # parallel
    y = -2.6
    a = block(ax, 3.1, y + 0.8, "$G_1$", w=1.2, h=0.7)
    b = block(ax, 3.1, y - 0.8, "$G_2$", w=1.2, h=0.7)
    takeoff(ax, 1.4, y)
    ax.plot([0.4, 1.4], [y, y], "k-", lw=1.1)
    arrow(ax, [(1.4, y), (1.4, y + 0.8), (a[0], y + 0.8)])
    arrow(ax, [(1.4, y), (1.4, y - 0.8), (b[0], y - 0.8)])
    r = junction(ax, 5.0, y, signs=())
    ax.text(5.3, y + 0.35, "+", fontsize=11)
    ax.text(5.3, y - 0.6, "+", fontsize=11)
    arrow(ax, [(a[1], y + 0.8), (5.0, y + 0.8), (5.0, y + r)])
    arrow(ax, [(b[1], y - 0.8), (5.0, y - 0.8), (5.0, y - r)])
    arrow(ax, [(5.0 + r, y), (6.6, y)])
    ax.text(0.0, y + 1.3, "parallel", fontsize=11, weight="bold")
    # feedback
    y = -5.6
    r = junction(ax, 1.4, y)
    g = block(ax, 3.4, y, "$G$", w=1.2, h=0.7)
    h = block(ax, 3.4, y - 1.2, "$H$", w=1.2, h=0.6)
    arrow(ax, [(0.4, y), (1.4 - r, y)])
    arrow(ax, [(1.4 + r, y), (g[0], y)])
    arrow(ax, [(g[1], y), (6.6, y)])
    takeoff(ax, 5.2, y)
    arrow(ax, [(5.2, y), (5.2, y - 1.2), (h[1], y - 1.2)])
    arrow(ax, [(h[0], y - 1.2), (1.4, y - 1.2), (1.4, y - r)])
    ax.text(0.0, y + 0.75, "feedback", fontsize=11, weight="bold")
    # the equivalents
    for yy, text in ((0.0, "$G_2\\,G_1$"), (-2.6, "$G_1 + G_2$"), (-5.6, "$\\dfrac{G}{1 + G\\,H}$")):
        ax.text(7.3, yy, r"$\Rightarrow$", fontsize=16, ha="center", va="center")
        e = block(ax, 9.9, yy, text, w=2.0, h=0.9 if "dfrac" in text else 0.7, color=PLANT, fontsize=11)
        arrow(ax, [(8.0, yy), (e[0], yy)])
        arrow(ax, [(e[1], yy), (12.1, yy)])
    fig.tight_layout()
    return fig


def tachometer_reduction(step=0):
    """The tachometer loop of chapter 1, section 5, after ``step`` reduction steps (0 = as built, 3 = one block).

    The part that the next step reduces is framed by a dashed line.

    Parameters
    ----------
    step : {0, 1, 2, 3}
        How many reduction steps have been applied (see :data:`REDUCTION_STEPS`).

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    ValueError
        If ``step`` is not 0, 1, 2 or 3.

    Examples
    --------
    >>> tachometer_reduction(2).axes[0].get_title()
    'Tachometer loop, step 2 of 3'
    """
    if step not in (0, 1, 2, 3):
        raise ValueError(f"step must be 0, 1, 2 or 3, got {step!r}")
    title = "Tachometer loop as built" if step == 0 else f"Tachometer loop, step {step} of 3"
    fig, ax = canvas(10.5, 3.9, (-0.3, 14.3), (-3.7, 1.6), title)
    y, y_outer = 0.0, -2.3
    x_in = 0.0
    frame = None
    if step == 3:
        b = block(ax, 6.6, y, r"$\dfrac{A}{Js^2 + (B + A k_v)\,s + A}$", w=4.2, h=1.2, color=PLANT, fontsize=12)
        arrow(ax, [(x_in, y), (b[0], y)], r"$\theta_{ref}$")
        arrow(ax, [(b[1], y), (13.8, y)], r"$\theta$")
    else:
        r = junction(ax, 1.3, y)
        arrow(ax, [(x_in, y), (1.3 - r, y)], r"$\theta_{ref}$")
        if step == 0:
            r2 = junction(ax, 3.4, y)
            arrow(ax, [(1.3 + r, y), (3.4 - r2, y)], "$e$")
            amp = block(ax, 5.0, y, "$A$", w=1.0, h=0.8)
            arrow(ax, [(3.4 + r2, y), (amp[0], y)])
            rot = block(ax, 7.6, y, r"$\dfrac{1}{Js + B}$", w=1.7, h=1.0, color=PLANT)
            arrow(ax, [(amp[1], y), (rot[0], y)], r"$\tau$")
            integ = block(ax, 11.0, y, r"$\dfrac{1}{s}$", w=1.0, h=1.0, color=PLANT)
            arrow(ax, [(rot[1], y), (integ[0], y)], r"$\dot\theta$", where=0.3)
            takeoff(ax, 9.4, y)
            kv = block(ax, 6.3, -1.2, "$k_v$", w=1.0, h=0.6)
            arrow(ax, [(9.4, y), (9.4, -1.2), (kv[1], -1.2)])
            arrow(ax, [(kv[0], -1.2), (3.4, -1.2), (3.4, y - r2)])
            frame = (2.8, -2.0, 6.9, 2.6)                 # the inner loop
            x_out = integ[1]
            ax.text(6.3, -1.6, "tachometer", ha="center", va="top", fontsize=8, color="0.3")
        elif step == 1:
            inner = block(ax, 5.2, y, r"$\dfrac{A}{Js + B + A k_v}$", w=2.6, h=1.1)
            arrow(ax, [(1.3 + r, y), (inner[0], y)], "$e$")
            integ = block(ax, 9.4, y, r"$\dfrac{1}{s}$", w=1.0, h=1.0, color=PLANT)
            arrow(ax, [(inner[1], y), (integ[0], y)], r"$\dot\theta$")
            frame = (3.6, -0.8, 6.7, 1.7)                 # the series pair
            x_out = integ[1]
        else:
            fwd = block(ax, 6.2, y, r"$\dfrac{A}{s\,(Js + B + A k_v)}$", w=3.2, h=1.1)
            arrow(ax, [(1.3 + r, y), (fwd[0], y)], "$e$")
            frame = (0.8, -2.95, 12.0, 3.7)               # the outer loop
            x_out = fwd[1]
        arrow(ax, [(x_out, y), (13.8, y)], r"$\theta$", where=0.8)
        takeoff(ax, 12.6, y)
        arrow(ax, [(12.6, y), (12.6, y_outer), (1.3, y_outer), (1.3, y - r)])
        ax.text(7.0, y_outer - 0.1, "position sensor (unity feedback)", ha="center", va="top", fontsize=8,
                color="0.3")
    if frame is not None:
        x0, y0, w, h = frame
        ax.add_patch(mpatches.FancyBboxPatch((x0, y0), w, h, boxstyle="round,pad=0.05", fc="none", ec="C3",
                                             ls="--", lw=1.1))
        nxt = REDUCTION_STEPS[step + 1].split(":")[0]
        ax.text(x0 + w / 2, y0 + h + 0.08, f"reduced next ({nxt})", ha="center", va="bottom", fontsize=8,
                color="C3")
    ax.text(7.0, -3.65, REDUCTION_STEPS[step], ha="center", va="bottom", fontsize=10)
    fig.tight_layout()
    return fig
