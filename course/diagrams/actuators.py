"""Diagrams of chapter 6: the armature circuit of a DC motor with its rotor, and a gear pair."""
from __future__ import annotations

import matplotlib.patches as mpatches
import matplotlib.pyplot as plt
import numpy as np
import schemdraw
import schemdraw.elements as elm

__all__ = ["motor_circuit", "gearbox"]


def motor_circuit():
    """The permanent-magnet DC motor: supply, winding resistance and inductance, back-emf, and the rotor it drives.

    Drawn with schemdraw's circuit elements; the rotor beside it is matplotlib patches.

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> motor_circuit().axes[0].get_title()
    'DC motor: the armature circuit (eq. 6.1) and the rotor it drives (eq. 6.2)'
    """
    fig, ax = plt.subplots(figsize=(9.5, 3.8))
    drawing = schemdraw.Drawing(canvas=ax, show=False)
    drawing += elm.SourceV().up().label("$V$")
    drawing += elm.Resistor().right().label("$R$")
    drawing += elm.Inductor2().right().label("$L$")
    drawing += (emf := elm.SourceV().down().reverse())
    drawing += elm.Line().left().tox(0)
    drawing.draw(show=False)
    ax.annotate("", xy=(1.0, 3.45), xytext=(0.25, 3.45), arrowprops=dict(arrowstyle="-|>", lw=1.2, color="C3"))
    ax.text(0.6, 3.55, "$I$", color="C3", fontsize=12, ha="center", va="bottom")
    ax.text(0.0, -0.25, "supply", ha="center", va="top", fontsize=9)
    ax.text(emf.center[0], -0.25, "back-emf\n" r"$V_b = K_b\,\omega$", ha="center", va="top", fontsize=10)
    ax.text(3.0, 1.5, r"$V = R\,I + L\,\dfrac{dI}{dt} + K_b\,\omega$", ha="center", va="center", fontsize=11)
    # the rotor, coupled to the back-emf source (the same armature)
    c = np.array([10.0, 1.5])
    ax.plot([emf.center[0] + 0.6, c[0] - 0.95], [emf.center[1], c[1]], ls=(0, (4, 3)), color="0.4", lw=1.0)
    ax.text(7.7, 1.65, "same armature", ha="center", fontsize=8, color="0.3")
    ax.add_patch(mpatches.Circle(c, 0.85, fc="#cfcfcf", ec="k", lw=1.0))
    ax.add_patch(mpatches.Circle(c, 0.12, fc="k"))
    ax.add_patch(mpatches.Rectangle((c[0] + 0.85, c[1] - 0.1), 1.3, 0.2, fc="0.45", ec="k"))
    ax.annotate("", xy=(c[0] - 0.45, c[1] + 1.15), xytext=(c[0] + 0.45, c[1] + 1.15),
                arrowprops=dict(arrowstyle="->", connectionstyle="arc3,rad=0.45", lw=1.0, color="C3"))
    ax.text(c[0], c[1] + 1.5, r"$\tau = K_t\,I$,  $\omega = \dot\theta$", ha="center", color="C3", fontsize=10)
    ax.text(c[0], c[1] - 1.1, "rotor $J$, friction $B$\n" r"$J\dot\omega + B\omega = K_t I - \tau_L$", ha="center",
            va="top", fontsize=10)
    ax.text(c[0] + 1.6, c[1] + 0.25, r"load $\tau_L$", fontsize=9, ha="center")
    ax.set_xlim(-1.6, 12.6)
    ax.set_ylim(-1.4, 4.4)
    ax.set_aspect("equal")
    ax.axis("off")
    ax.set_title("DC motor: the armature circuit (eq. 6.1) and the rotor it drives (eq. 6.2)")
    fig.tight_layout()
    return fig


def _gear(ax, centre, radius, teeth, color):
    """A spur gear: a toothed outline around ``centre``."""
    phi = np.linspace(0.0, 2 * np.pi, 40 * teeth)
    rr = radius + 0.08 * radius ** 0.3 * np.clip(3 * np.sin(teeth * phi), -1, 1)
    ax.fill(centre[0] + rr * np.cos(phi), centre[1] + rr * np.sin(phi), fc=color, ec="k", lw=0.8)
    ax.add_patch(mpatches.Circle(centre, 0.1, fc="k"))


def gearbox(reduction=3):
    """A gear pair: a small motor pinion drives a large load gear, so ``eta = theta_L / theta_M = r_M / r_L < 1``.

    Parameters
    ----------
    reduction : float, optional
        Drawn ratio of the gear radii ``r_L / r_M`` (the diagram's proportions only), greater than 1.

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    ValueError
        If ``reduction`` is not greater than 1.

    Examples
    --------
    >>> gearbox(2.5).axes[0].get_title()
    'Gearbox: eta = theta_L / theta_M = r_M / r_L (drawn 2.5:1)'
    """
    if not reduction > 1:
        raise ValueError(f"reduction must be greater than 1 (a reduction), got {reduction!r}")
    fig, ax = plt.subplots(figsize=(9.0, 4.2))
    r_m = 0.55
    r_l = r_m * reduction
    cm, cl = np.array([0.0, 0.0]), np.array([r_m + r_l, 0.0])
    _gear(ax, cm, r_m, 8, "#f4e3c1")
    _gear(ax, cl, r_l, int(round(8 * reduction)), "#dce8f5")
    # motor body behind the pinion, load inertia on the output shaft
    ax.add_patch(mpatches.Rectangle((cm[0] - 2.6, -0.45), 1.6, 0.9, fc="#cfcfcf", ec="k"))
    ax.plot([cm[0] - 1.0, cm[0]], [0, 0], color="0.3", lw=4)
    ax.text(cm[0] - 1.8, 0.0, "motor", ha="center", va="center", fontsize=9)
    ax.text(cm[0] - 1.8, -0.75, "$J_M$, $B_M$", ha="center", va="top", fontsize=10)
    x_load = cl[0] + r_l + 0.5
    ax.plot([cl[0], x_load + 0.8], [0, 0], color="0.3", lw=4)
    ax.add_patch(mpatches.Rectangle((x_load + 0.8, -0.7), 0.6, 1.4, fc="0.55", ec="k"))
    ax.text(x_load + 1.1, -0.95, "load\n$J_L$, $B_L$", ha="center", va="top", fontsize=10)
    # radii and angles
    ax.annotate("", xy=cm + [0, r_m], xytext=cm, arrowprops=dict(arrowstyle="->", lw=0.9))
    ax.text(cm[0] + 0.08, cm[1] + 0.3 * r_m, "$r_M$", fontsize=10)
    ax.annotate("", xy=cl + [0, -r_l], xytext=cl, arrowprops=dict(arrowstyle="->", lw=0.9))
    ax.text(cl[0] + 0.1, cl[1] - 0.5 * r_l, "$r_L$", fontsize=10)
    ax.annotate("", xy=cm + [-0.4, r_m + 0.35], xytext=cm + [0.4, r_m + 0.35],
                arrowprops=dict(arrowstyle="->", connectionstyle="arc3,rad=0.4", lw=1.0, color="C3"))
    ax.text(cm[0], cm[1] + r_m + 0.6, r"$\theta_M$, $\tau_{in}$", color="C3", ha="center", fontsize=10)
    ax.annotate("", xy=cl + [0.6, r_l + 0.3], xytext=cl + [-0.6, r_l + 0.3],
                arrowprops=dict(arrowstyle="->", connectionstyle="arc3,rad=-0.3", lw=1.0, color="C0"))
    ax.text(cl[0], cl[1] + r_l + 0.6, r"$\theta_L = \eta\,\theta_M$, $\tau_{out} = \tau_{in}/\eta$", color="C0",
            ha="center", fontsize=10)
    ax.text(0.5 * (cm[0] + x_load), -r_l - 0.7,
            r"seen from the motor: $J_{eff} = J_M + \eta^2 J_L$;   seen from the load: "
            r"$J_{bd} = J_L + J_M/\eta^2$", ha="center", va="top", fontsize=10)
    ax.set_xlim(cm[0] - 2.8, x_load + 1.7)
    ax.set_ylim(-r_l - 1.4, r_l + 1.1)
    ax.set_aspect("equal")
    ax.axis("off")
    ax.set_title(f"Gearbox: eta = theta_L / theta_M = r_M / r_L (drawn {reduction:g}:1)")
    fig.tight_layout()
    return fig
