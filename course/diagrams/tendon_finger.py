"""Diagrams of chapter 8: how the tendons are routed, and the two loops of the two-time-scale controller.

Drawn with matplotlib patches, so they need nothing beyond the plotting stack; every function
returns a :class:`matplotlib.figure.Figure`.
"""
from __future__ import annotations

import matplotlib.patches as mpatches
import matplotlib.pyplot as plt
import numpy as np

__all__ = ["tendon_routing", "force_loop", "virtual_impedance", "two_time_scale_loops"]


def _box(ax, x, y, text, w=1.6, h=0.7, color="#e8f0fa", fontsize=9):
    """A labelled block centred at (x, y); returns its (left, right, bottom, top) edges."""
    ax.add_patch(mpatches.FancyBboxPatch((x - w / 2, y - h / 2), w, h, boxstyle="round,pad=0.04",
                                         fc=color, ec="k", lw=1.0))
    ax.text(x, y, text, ha="center", va="center", fontsize=fontsize)
    return x - w / 2, x + w / 2, y - h / 2, y + h / 2


def _arrow(ax, points, text=None, where=0.5, offset=(0.0, 0.12), fontsize=9, color="k"):
    """A polyline with an arrow head at its last point, optionally labelled near one of its segments."""
    points = np.asarray(points, float)
    ax.plot(points[:-1, 0], points[:-1, 1], color=color, lw=1.1)
    ax.annotate("", xy=points[-1], xytext=points[-2],
                arrowprops=dict(arrowstyle="-|>", color=color, lw=1.1, shrinkA=0, shrinkB=0))
    if text:
        seg = min(int(where * (len(points) - 1)), len(points) - 2)
        mid = 0.5 * (points[seg] + points[seg + 1])
        ax.text(mid[0] + offset[0], mid[1] + offset[1], text, ha="center", va="bottom", fontsize=fontsize)


def tendon_routing(radius_label="r"):
    """The finger of chapter 8: two motors in the palm pull two tendons that wrap one joint from either side.

    Parameters
    ----------
    radius_label : str, optional
        How the pulley radius is labelled.

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> fig = tendon_routing()
    >>> len(fig.axes)
    1
    """
    fig, ax = plt.subplots(figsize=(9, 4.2))
    R_m, R_j = 0.45, 0.55                       # drawn radii of the motor and joint pulleys
    motors = [(1.0, 2.6), (1.0, 0.4)]
    joint = (6.0, 1.5)
    for i, (x, y) in enumerate(motors):
        ax.add_patch(mpatches.Rectangle((x - 1.45, y - 0.35), 0.9, 0.7, fc="#cfcfcf", ec="k"))    # motor body
        ax.add_patch(mpatches.Circle((x, y), R_m, fc="#f4e3c1", ec="k"))
        ax.plot([x, x + R_m * np.cos(0.8)], [y, y + R_m * np.sin(0.8)], "k-", lw=0.8)
        ax.text(x - 1.0, y, f"motor {i + 1}\n$B$", ha="center", va="center", fontsize=8)
        ax.annotate("", xy=(x + 0.25, y - 0.52), xytext=(x - 0.25, y - 0.52),
                    arrowprops=dict(arrowstyle="->", connectionstyle="arc3,rad=0.4", lw=0.9))
        ax.text(x, y - 0.78, rf"$\theta_{i + 1}$, $\tau_{{m,{i + 1}}}$", ha="center", va="top", fontsize=9)
    # tendon 1 leaves the top of motor 1 and wraps the top of the joint pulley; tendon 2 the bottom
    top = joint[1] + R_j
    bottom = joint[1] - R_j
    ax.plot([motors[0][0], 3.3, joint[0]], [motors[0][1] + R_m, top + 0.0, top], color="C0", lw=2)
    ax.plot([motors[1][0], 3.3, joint[0]], [motors[1][1] - R_m, bottom, bottom], color="C3", lw=2)
    ax.text(3.0, 2.55, r"tendon 1: force $f_{t,1} = \phi(s_1)$", color="C0", fontsize=9, ha="center")
    ax.text(3.0, 0.2, r"tendon 2: force $f_{t,2} = \phi(s_2)$", color="C3", fontsize=9, ha="center")
    # tendon guides (where friction grows with the pretension in the thesis's hand)
    for y in (top, bottom):
        ax.add_patch(mpatches.Circle((3.3, y), 0.07, fc="w", ec="k"))
    ax.text(3.3, 1.5, "guides", ha="center", va="center", fontsize=8, color="0.3")
    # the joint pulley and the link
    ax.add_patch(mpatches.Circle(joint, R_j, fc="#f4e3c1", ec="k"))
    ax.add_patch(mpatches.Circle(joint, 0.06, fc="k"))
    q = np.deg2rad(20)
    tip = (joint[0] + 2.6 * np.cos(q), joint[1] + 2.6 * np.sin(q))
    ax.plot([joint[0], tip[0]], [joint[1], tip[1]], color="0.25", lw=7, solid_capstyle="round")
    ax.plot([joint[0], joint[0] + 1.3], [joint[1], joint[1]], "k--", lw=0.7)
    ax.add_patch(mpatches.Arc(joint, 1.9, 1.9, theta1=0, theta2=20, lw=1.0))
    ax.text(joint[0] + 1.1, joint[1] + 0.17, "$q$", fontsize=10)
    ax.text(tip[0] - 0.5, tip[1] + 0.35, "link, inertia $M$\n(joint friction $D_q$)", fontsize=8, ha="center")
    ax.annotate("", xy=(joint[0], bottom + 0.02), xytext=joint,
                arrowprops=dict(arrowstyle="<->", lw=0.8))
    ax.text(joint[0] - 0.15, joint[1] - 0.3, radius_label, fontsize=9, ha="right")
    ax.text(4.6, 3.55, r"$s = E\theta - Pq$,  $P = [r, -r]^T$:  turning the joint by $+q$ pays out tendon 1 and "
            r"takes in tendon 2", fontsize=9, ha="center")
    ax.text(4.6, -1.0, r"joint torque $P^T f_t = r\,(f_{t,1} - f_{t,2})$;  pulling both tendons equally "
            r"(pretension) moves nothing but stiffens the joint", fontsize=9, ha="center")
    ax.set_xlim(-0.6, 9.2)
    ax.set_ylim(-1.25, 3.8)
    ax.set_aspect("equal")
    ax.axis("off")
    ax.set_title("Tendon routing of the finger: two motors, two antagonistic tendons, one joint")
    fig.tight_layout()
    return fig


def two_time_scale_loops():
    """The cascade of chapter 8: a slow joint-impedance loop around fast tendon-force loops.

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> fig = two_time_scale_loops()
    >>> fig.axes[0].get_title()
    'The two loops of the tendon-finger controller'
    """
    fig, ax = plt.subplots(figsize=(11, 4.4))
    y = 2.0
    imp = _box(ax, 1.9, y, "impedance law\n" r"$K_{p,imp}(q_{des}-q) - K_{d,imp}\dot q$", w=2.3, h=0.9)
    dist = _box(ax, 4.6, y, "tendon forces\n" r"$(P^T)^+\tau_{des} + \alpha h$", w=2.0, h=0.9)
    force = _box(ax, 7.3, y, "force law (per motor)\n" r"$E^T(f_{des} + K_p\,\Delta\theta + K_d\,\Delta\dot\theta$"
                 "\n" r"$+\ \hat b)$", w=2.4, h=1.0, color="#fde9d9")
    motor = _box(ax, 10.0, y, "motors + tendons\n" r"$B\ddot\theta = -E^Tf_t + \tau_m + b$", w=2.2, h=0.9,
                 color="#fde9d9")
    link = _box(ax, 12.7, y, "link\n" r"$M\ddot q + D_q\dot q = P^Tf_t$", w=1.9, h=0.9)
    _arrow(ax, [(0.0, y), (imp[0], y)], r"$q_{des}$")
    _arrow(ax, [(imp[1], y), (dist[0], y)], r"$\tau_{des}$")
    _arrow(ax, [(dist[1], y), (force[0], y)], r"$f_{des}$")
    _arrow(ax, [(force[1], y), (motor[0], y)], r"$\tau_m$")
    _arrow(ax, [(motor[1], y), (link[0], y)], r"$f_t$")
    _arrow(ax, [(link[1], y), (14.4, y)], r"$q$")
    # inner (fast) loop: motor state back to the force law
    _arrow(ax, [(10.0, motor[2]), (10.0, 0.9), (7.3, 0.9), (7.3, force[2])], r"$\theta,\ \dot\theta$ (fast)",
           where=0.5, offset=(0.0, -0.42), color="C3")
    # the link motion the force law must follow (theta_des depends on q, relative damping on q')
    _arrow(ax, [(13.9, y), (13.9, 0.3), (7.7, 0.3), (7.7, force[2])], color="0.4")
    ax.text(12.6, 0.2, r"$q,\ \dot q$ enter $\theta_{des}$ and $\dot\theta_{des} = E^{-1}P\dot q$", color="0.3",
            fontsize=9, ha="center", va="top")
    # outer (slow) loop: joint state back to the impedance law
    _arrow(ax, [(14.1, y), (14.1, 3.55), (1.9, 3.55), (1.9, imp[3])], r"$q,\ \dot q$ (slow)", where=0.5,
           offset=(0.0, 0.05), color="C0")
    ax.add_patch(mpatches.FancyBboxPatch((5.9, 0.05), 5.4, 2.8, boxstyle="round,pad=0.05", fc="none", ec="C3",
                                         ls="--", lw=1.0))
    ax.text(8.6, 2.95, "fast loop: tendon force, ~1000 rad/s, sampled every 333 µs", color="C3", fontsize=9,
            ha="center")
    ax.text(0.1, 3.7, "slow loop: joint impedance, ~50-100 rad/s", color="C0", fontsize=9, ha="left",
            va="bottom")
    ax.set_xlim(-0.1, 14.6)
    ax.set_ylim(-0.5, 4.2)
    ax.axis("off")
    ax.set_title("The two loops of the tendon-finger controller")
    fig.tight_layout()
    return fig


def _spring(ax, p0, p1, turns=6, amplitude=0.12, **style):
    """A zig-zag spring between two points."""
    p0, p1 = np.asarray(p0, float), np.asarray(p1, float)
    d = p1 - p0
    length = np.hypot(*d)
    u, n = d / length, np.array([-d[1], d[0]]) / length
    s = np.linspace(0.15, 0.85, 2 * turns + 1)
    off = amplitude * np.array([0.0] + [(-1) ** i for i in range(2 * turns - 1)] + [0.0])
    pts = [p0] + [p0 + si * d + oi * n for si, oi in zip(s, off)] + [p1]
    pts = np.array(pts)
    ax.plot(pts[:, 0], pts[:, 1], **({"color": "k", "lw": 1.2} | style))


def force_loop():
    """One tendon with the joint clamped: the motor winds an elastic tendon, the force loop sets its tension.

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> force_loop().axes[0].get_title()
    'The force loop: one motor, one elastic tendon, the joint clamped'
    """
    fig, ax = plt.subplots(figsize=(8, 2.8))
    ax.add_patch(mpatches.Rectangle((0.0, 0.65), 0.9, 0.7, fc="#cfcfcf", ec="k"))
    ax.text(0.45, 1.0, "motor\n$B$", ha="center", va="center", fontsize=8)
    ax.add_patch(mpatches.Circle((1.4, 1.0), 0.45, fc="#f4e3c1", ec="k"))
    ax.annotate("", xy=(1.65, 0.4), xytext=(1.15, 0.4),
                arrowprops=dict(arrowstyle="->", connectionstyle="arc3,rad=0.4", lw=0.9))
    ax.text(1.4, 0.15, r"$\theta$, $\tau_m$", ha="center", va="top", fontsize=9)
    _spring(ax, (1.4, 1.45), (5.2, 1.45), turns=9, color="C0", lw=1.6)
    ax.text(3.3, 1.7, r"tendon: $f_t = \phi(r\theta - Pq)$, stiffer as it stretches", ha="center", color="C0",
            fontsize=9)
    ax.add_patch(mpatches.Circle((5.7, 1.0), 0.45, fc="#f4e3c1", ec="k"))
    ax.plot([5.2, 5.7], [1.45, 1.45], color="C0", lw=1.6)
    for x in np.linspace(5.3, 6.1, 5):                       # the clamp
        ax.plot([x, x + 0.15], [0.35, 0.2], "k-", lw=0.8)
    ax.plot([5.25, 6.25], [0.35, 0.35], "k-", lw=1.2)
    ax.plot([5.7, 5.7], [0.35, 0.55], "k-", lw=2)
    ax.text(6.35, 0.55, "joint clamped ($q$ = const)", fontsize=8, va="center")
    _box(ax, 3.5, 0.45, r"force law: $f_{des}$ fed forward + PD on $\theta_{des} - \theta$", w=3.1, h=0.45,
         fontsize=8, color="#fde9d9")
    ax.set_xlim(-0.1, 8.0)
    ax.set_ylim(-0.05, 2.0)
    ax.set_aspect("equal")
    ax.axis("off")
    ax.set_title("The force loop: one motor, one elastic tendon, the joint clamped")
    fig.tight_layout()
    return fig


def virtual_impedance(q_des_deg=35.0, q_deg=15.0):
    """What the impedance law makes the joint feel: a virtual spring and damper pulling the link towards its target.

    Parameters
    ----------
    q_des_deg, q_deg : float, optional
        Target and actual joint angles drawn, degrees.

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> virtual_impedance().axes[0].get_title()
    'Impedance: a virtual spring and damper towards the target'
    """
    fig, ax = plt.subplots(figsize=(6.5, 3.4))
    c = np.array([0.0, 0.0])
    L = 3.0
    q, qd = np.deg2rad(q_deg), np.deg2rad(q_des_deg)
    tip = c + L * np.array([np.cos(q), np.sin(q)])
    target = c + L * np.array([np.cos(qd), np.sin(qd)])
    ax.plot([c[0], target[0]], [c[1], target[1]], "--", color="0.5", lw=1.0)
    ax.text(*(target + [0.05, 0.1]), r"target $q_{des}$", color="0.4", fontsize=9)
    ax.plot([c[0], tip[0]], [c[1], tip[1]], color="0.25", lw=7, solid_capstyle="round")
    ax.add_patch(mpatches.Circle(c, 0.25, fc="#f4e3c1", ec="k"))
    ax.text(*(tip + [0.1, -0.35]), "link $M$", fontsize=9)
    a, b = c + 2.0 * np.array([np.cos(q), np.sin(q)]), c + 2.0 * np.array([np.cos(qd), np.sin(qd)])
    _spring(ax, a, b, turns=4, amplitude=0.08, color="C3", lw=1.4)
    ax.text(*(0.5 * (a + b) + [0.15, -0.05]), r"$K_{p,imp}$", color="C3", fontsize=10)
    a2, b2 = c + 2.7 * np.array([np.cos(q), np.sin(q)]), c + 2.7 * np.array([np.cos(qd), np.sin(qd)])
    ax.plot([a2[0], b2[0]], [a2[1], b2[1]], color="C2", lw=4, alpha=0.6)
    ax.text(*(0.5 * (a2 + b2) + [0.15, 0.0]), r"$K_{d,imp}$ (damper)", color="C2", fontsize=10)
    ax.plot([0, 1.2], [0, 0], "k--", lw=0.7)
    ax.add_patch(mpatches.Arc(c, 1.6, 1.6, theta1=0, theta2=q_deg, lw=1.0))
    ax.text(0.95, 0.1, "$q$", fontsize=10)
    ax.text(-0.3, -0.9, r"$\tau_{des} = K_{p,imp}(q_{des} - q) - K_{d,imp}\dot q$: the tendons must deliver it",
            fontsize=9)
    ax.set_xlim(-0.6, 4.2)
    ax.set_ylim(-1.1, 2.6)
    ax.set_aspect("equal")
    ax.axis("off")
    ax.set_title("Impedance: a virtual spring and damper towards the target")
    fig.tight_layout()
    return fig
