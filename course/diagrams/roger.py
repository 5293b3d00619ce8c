"""Diagram of lab 7: Roger-the-Crab seen from above (body, eyes and baseline, two two-link arms, the ball).

Every length is taken from :mod:`course.models.roger`, so the picture changes when the model does.
"""
from __future__ import annotations

import math

import matplotlib.patches as mpatches
import matplotlib.pyplot as plt
import numpy as np

from course.models import roger as R

__all__ = ["geometry"]


#: The right arm's resting pose in the default picture (shoulder, elbow), rad.
RIGHT_ARM_REST = (-1.2, 1.6)


def _looking_and_reaching(ball):
    """Both eyes turned towards ``ball``; the arm on its side reaching for the near side of its surface."""
    q = list(R.HOME)
    for i, eye in enumerate(("left", "right")):
        ex, ey = R.eye_position(eye)
        q[i] = math.atan2(ball[1] - ey, ball[0] - ex)
    arm = R.choose_arm(*ball)
    s = np.asarray(R.shoulder_position(arm))
    towards = np.asarray(ball) - s
    target = s + towards * (1 - (R.R_BALL + R.R_TACTILE) / np.linalg.norm(towards))   # hand touching the ball
    k = 2 if arm == "left" else 4
    q[k:k + 2] = R.reach_angles(*target, arm)
    other = 4 if arm == "left" else 2
    q[other:other + 2] = RIGHT_ARM_REST if arm == "left" else (-RIGHT_ARM_REST[0], -RIGHT_ARM_REST[1])
    return tuple(float(v) for v in q)


def geometry(q=None, ball=(0.8, 0.35)):
    """Roger from above: body, the two pan eyes on their baseline, the two two-link arms, and a ball.

    Parameters
    ----------
    q : sequence of float, length 6, optional
        Joint angles in the simulator's order (``course.models.roger.DOF_NAMES``), rad. By default both eyes
        turn towards the ball and the arm on the ball's side reaches until its touch circle meets the ball.
    ball : tuple of float, optional
        Ball centre in the body frame, m; the rays from the eyes to it are drawn with their bearings.

    Returns
    -------
    matplotlib.figure.Figure
        The arms are the lines with gids ``"arm-left"`` and ``"arm-right"`` (shoulder, elbow, hand).

    Examples
    --------
    >>> fig = geometry()
    >>> fig.axes[0].get_title()
    'Roger-the-Crab from above (body frame: x ahead, y to the left)'
    """
    q = _looking_and_reaching(ball) if q is None else tuple(q)
    if len(q) != len(R.DOF_NAMES):
        raise ValueError(f"q needs {len(R.DOF_NAMES)} angles {R.DOF_NAMES}, got {len(q)}")
    fig, ax = plt.subplots(figsize=(8.0, 8.0))
    ax.add_patch(mpatches.Circle((0.0, 0.0), R.R_BASE, fc="#f4e3c1", ec="k", lw=1.0, zorder=1))
    ax.text(0.07, -R.R_BASE - 0.01, f"body, radius {R.R_BASE:g} m", ha="left", va="top", fontsize=8)
    # the ball and the rays the eyes see it along
    ax.add_patch(mpatches.Circle(ball, R.R_BALL, fc="#f6c6c6", ec="C3", lw=1.2))
    ax.plot(*ball, "+", color="C3")
    ax.text(ball[0], ball[1] + R.R_BALL + 0.03, f"ball, radius {R.R_BALL:g} m", ha="center", fontsize=9,
            color="C3")
    half_fov = math.atan2(R.NPIXELS / 2, R.FOCAL_LENGTH)
    for i, (eye, col) in enumerate((("left", "C0"), ("right", "C2"))):
        ex, ey = R.eye_position(eye)
        gaze = q[i]
        ax.add_patch(mpatches.Wedge((ex, ey), 0.45, math.degrees(gaze - half_fov), math.degrees(gaze + half_fov),
                                    fc=col, alpha=0.12, ec="none"))
        ax.plot([ex, ball[0]], [ey, ball[1]], "--", color=col, lw=1.0)
        ax.plot([ex, ex + R.L_EYE * math.cos(gaze)], [ey, ey + R.L_EYE * math.sin(gaze)], color=col, lw=2.5)
        ax.plot(ex, ey, "o", color=col, ms=5, zorder=3)
        bearing = math.atan2(ball[1] - ey, ball[0] - ex)
        ax.add_patch(mpatches.Arc((ex, ey), 0.7 + 0.12 * i, 0.7 + 0.12 * i, theta1=min(0, math.degrees(bearing)),
                                  theta2=max(0, math.degrees(bearing)), color=col, lw=0.9))
        ax.text(ex + 0.4 + 0.06 * i, ey + (0.5 + 0.06 * i) * math.sin(bearing / 2) - 0.02,
                rf"$\gamma_{eye[0].upper()}$", color=col, fontsize=11)
    ax.plot([-0.3, 0.55], [R.BASELINE, R.BASELINE], ":", color="0.5", lw=0.8)
    ax.plot([-0.3, 0.55], [-R.BASELINE, -R.BASELINE], ":", color="0.5", lw=0.8)
    ax.annotate("", xy=(-0.27, R.BASELINE), xytext=(-0.27, -R.BASELINE), arrowprops=dict(arrowstyle="<->", lw=0.8))
    ax.text(-0.3, 0.0, f"2b = {2 * R.BASELINE:g} m\n(baseline)", ha="right", va="center", fontsize=9)
    ax.text(0.07, -0.25, f"eyes at (0, ±b), pan only (±{math.degrees(R.EYE_LIMIT):g}°);\n"
            f"field of view ±{math.degrees(half_fov):g}°, {R.NPIXELS} pixels, f = {R.FOCAL_LENGTH:g} px",
            fontsize=8, va="top")
    # the arms
    for arm, (i, j), col in (("left", (2, 3), "C0"), ("right", (4, 5), "C2")):
        sx, sy = R.shoulder_position(arm)
        elbow = (sx + R.L_ARM1 * math.cos(q[i]), sy + R.L_ARM1 * math.sin(q[i]))
        hand = (elbow[0] + R.L_ARM2 * math.cos(q[i] + q[j]), elbow[1] + R.L_ARM2 * math.sin(q[i] + q[j]))
        ax.plot([sx, elbow[0], hand[0]], [sy, elbow[1], hand[1]], "-", color="0.3", lw=5, solid_capstyle="round",
                gid=f"arm-{arm}", zorder=2)
        ax.plot([sx, elbow[0], hand[0]], [sy, elbow[1], hand[1]], "o", color="k", ms=5, zorder=3)
        ax.add_patch(mpatches.Circle(hand, R.R_TACTILE, fc="none", ec=col, lw=1.3, zorder=3))
        side = 1 if arm == "left" else -1
        ax.text(0.5 * (sx + elbow[0]) + 0.05, 0.5 * (sy + elbow[1]), f"$l_1$ = {R.L_ARM1:g} m", fontsize=9,
                va="center")
        ax.text(0.5 * (elbow[0] + hand[0]) + 0.05, 0.5 * (elbow[1] + hand[1]), f"$l_2$ = {R.L_ARM2:g} m",
                fontsize=9, va="center")
        dy = -0.17 if arm == R.choose_arm(*ball) else side * 0.05        # keep the label off the ball
        ax.text(hand[0] + 0.1, hand[1] + dy, f"{arm} hand: touch circle\nradius {R.R_TACTILE:g} m",
                fontsize=8, va="center", color=col)
        ax.text(sx - 0.05, sy + side * 0.06, f"{arm} shoulder (0, {side * R.SHOULDER_Y:+g})", fontsize=8,
                ha="right", va="center")
        ax.text(elbow[0] - 0.05, elbow[1], f"{R.M_ARM1:g} kg", fontsize=8, ha="right", va="center")
    points = np.array([R.hand_positions(q)[0], R.hand_positions(q)[1], ball, (0.0, 0.0)])
    lo, hi = points.min(axis=0) - 0.45, points.max(axis=0) + 0.45
    lo[0], hi[0] = min(lo[0], -0.7), max(hi[0], 1.3)
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    corner = lo + 0.08
    ax.annotate("", xy=corner + [0.2, 0.0], xytext=corner, arrowprops=dict(arrowstyle="-|>", lw=1.0))
    ax.text(corner[0] + 0.21, corner[1], "x (ahead)", fontsize=8, va="center")
    ax.annotate("", xy=corner + [0.0, 0.2], xytext=corner, arrowprops=dict(arrowstyle="-|>", lw=1.0))
    ax.text(corner[0], corner[1] + 0.21, "y (left)", fontsize=8, ha="center", va="bottom")
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title("Roger-the-Crab from above (body frame: x ahead, y to the left)")
    fig.tight_layout()
    return fig
