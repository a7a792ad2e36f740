"""Fig 1: the block diagrams. A: a canonical PID controller. B: the paper's controller,
the OSC as the PD part and the spiking network as the integral part.

Both start at a summing junction that forms the error e = x* - x from the target x*
and the fed-back end-effector position x. Every box lies inside the axes.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
from matplotlib.patches import FancyArrowPatch, FancyBboxPatch

LINE = {"color": "black", "lw": 1.2}
PLANT = "#f5e3dd"
NETWORK = "#e5f5dd"
CONTROL = "#dde8f5"
MINUS = "\u2212"  # a typographic minus sign at the junction's fed-back input


def _box(ax, centre, text, width=0.15, height=0.14, color=CONTROL) -> None:
    x, y = centre
    ax.add_patch(
        FancyBboxPatch((x - width / 2, y - height / 2), width, height,
                       boxstyle="round,pad=0.01", facecolor=color, edgecolor="black")
    )  # fmt: skip
    ax.text(x, y, text, ha="center", va="center", fontsize=9)


def _junction(ax, centre, signs: dict[str, str]) -> None:
    """A summing junction (a marker, so round whatever the axes' shape); ``signs`` puts
    '+' or '-' beside its inputs ('left', 'below')."""
    x, y = centre
    ax.plot(x, y, "o", markersize=20, markerfacecolor="white", markeredgecolor="black", mew=1.2)
    ax.text(x, y, "Σ", ha="center", va="center", fontsize=9)
    offsets = {"left": (-0.045, 0.04), "below": (0.025, -0.06), "above": (0.025, 0.05)}
    for side, sign in signs.items():
        dx, dy = offsets[side]
        ax.text(x + dx, y + dy, sign, ha="center", va="center", fontsize=11)


def _arrow(ax, start, end, text="", dy=0.035) -> None:
    ax.add_patch(FancyArrowPatch(start, end, arrowstyle="-|>", mutation_scale=12, **LINE))
    if text:
        ax.text((start[0] + end[0]) / 2, (start[1] + end[1]) / 2 + dy, text,
                ha="center", fontsize=8)  # fmt: skip


def _feedback(ax, x_from, y_from, x_to, y_to, y_low, text, text_x=None) -> None:
    """An elbow line down from one block, along the bottom, and up into another."""
    ax.plot([x_from, x_from, x_to], [y_from, y_low, y_low], **LINE)
    _arrow(ax, (x_to, y_low), (x_to, y_to))
    x = (x_from + x_to) / 2 if text_x is None else text_x
    ax.text(x, y_low + 0.03, text, ha="center", fontsize=8)


def _panel(ax, title: str) -> None:
    ax.set_xlim(0, 1)
    ax.set_ylim(0, 1)
    ax.axis("off")
    ax.set_title(title, loc="left")


def _pid(ax) -> None:
    _box(ax, (0.08, 0.55), "target\nx*", width=0.12)
    _junction(ax, (0.22, 0.55), {"left": "+", "below": MINUS})
    _arrow(ax, (0.14, 0.55), (0.2, 0.55))
    for y, text in ((0.82, "P: Kp e"), (0.55, "I: Ki ∫e dt"), (0.28, "D: Kd ė")):
        _box(ax, (0.45, y), text)
        _arrow(ax, (0.24, 0.55), (0.375, y), "e" if y == 0.82 else "")
        _arrow(ax, (0.525, y), (0.66, 0.55))
    _junction(ax, (0.68, 0.55), {})
    _box(ax, (0.87, 0.55), "arm\n+ load", width=0.16, color=PLANT)
    _arrow(ax, (0.7, 0.55), (0.79, 0.55), "u")
    _feedback(ax, 0.87, 0.48, 0.22, 0.495, 0.1, "feedback x")


def _adaptive(ax) -> None:
    _box(ax, (0.08, 0.7), "target\nx*", width=0.12)
    _junction(ax, (0.22, 0.7), {"left": "+", "below": MINUS})
    _arrow(ax, (0.14, 0.7), (0.2, 0.7))
    _box(ax, (0.42, 0.7), "OSC (PD)\nKp=200, null-space Kd=10", width=0.26)
    _arrow(ax, (0.24, 0.7), (0.29, 0.7), "e")
    _box(ax, (0.42, 0.33), "SNN (integral part):\nLIF ensembles,\nPES-learned decoders",
         width=0.26, height=0.17, color=NETWORK)  # fmt: skip
    _arrow(ax, (0.42, 0.63), (0.42, 0.415), "training signal  ", dy=0.0)
    _junction(ax, (0.68, 0.55), {})
    _arrow(ax, (0.55, 0.7), (0.664, 0.575), "u_osc")
    _arrow(ax, (0.55, 0.33), (0.664, 0.525), "u_adapt")
    _box(ax, (0.86, 0.55), "Jaco2 (MuJoCo)\n+ unmodelled load", width=0.2, color=PLANT)
    _arrow(ax, (0.7, 0.55), (0.76, 0.55), "u")
    _feedback(ax, 0.86, 0.48, 0.22, 0.645, 0.1, "feedback x (to Σ); q, q̇ scaled (to the SNN)", 0.66)
    _arrow(ax, (0.42, 0.1), (0.42, 0.245))


def block_diagram() -> plt.Figure:
    """Fig 1. A: canonical PID on the arm. B: OSC (PD) + spiking network (integral)."""
    figure, (ax_a, ax_b) = plt.subplots(2, 1, figsize=(9, 6.5))
    _panel(ax_a, "A: canonical PID controller")
    _pid(ax_a)
    _panel(ax_b, "B: OSC + spiking neural network adaptive controller")
    _adaptive(ax_b)
    figure.tight_layout()
    return figure
