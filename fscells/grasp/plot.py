"""Drawing force-flow diagrams (Definition 3): an arrow or an "o" per grid point and axis.

matplotlib is imported inside :func:`plot_force_flow` only (an optional extra). Files are
written through :func:`quasistatic.cli.framework.atomic_write`, so a failed plot never leaves a
half-written file.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from quasistatic.errors import InputError
from quasistatic.extras import require
from quasistatic.files import atomic_write, figure_format

from .forceflow import ForceFlowDiagram

__all__ = ["plot_force_flow", "PLANE_AXES"]

#: The in-plane axes of each view (horizontal, vertical on the page).
PLANE_AXES = {"top": ("x", "y"), "side": ("x", "z")}


def _draw(ax: Any, diagram: ForceFlowDiagram, axis: str) -> None:
    h, v = PLANE_AXES[diagram.view]
    ih, iv = "xyz".index(h), "xyz".index(v)
    P = np.array([p.position for p in diagram.points])
    step = 2 * diagram.extent / max(1, diagram.grid - 1) if diagram.grid > 1 else diagram.extent
    arrow = 0.7 * step
    for p, pos in zip(diagram.points, P, strict=True):
        x, y = pos[ih], pos[iv]
        if not p.feasible:
            ax.plot(x, y, marker="x", color="0.6", ms=4)
            continue
        s = p.flow[axis]
        if s == 0:
            ax.plot(x, y, marker="o", mfc="none", mec="tab:blue", ms=4)
            continue
        d = np.zeros(2)
        if axis == h:
            d[0] = s
        elif axis == v:
            d[1] = s
        else:  # the out-of-plane axis: a dot (+, toward the viewer) or a cross (-)
            ax.plot(x, y, marker="." if s > 0 else "+", color="tab:red", ms=6)
            continue
        ax.annotate(
            "",
            xy=(x + d[0] * arrow / 2, y + d[1] * arrow / 2),
            xytext=(x - d[0] * arrow / 2, y - d[1] * arrow / 2),
            arrowprops={"arrowstyle": "->", "color": "tab:red", "lw": 1.0},
        )
    e = diagram.extent * 1.08
    ax.set_xlim(-e, e)
    ax.set_ylim(-e, e)
    ax.set_aspect("equal")
    ax.set_xlabel(f"{h} [m]")
    ax.set_ylabel(f"{v} [m]")
    ax.set_title(f"{axis}-directional force flow")


def plot_force_flow(diagram: ForceFlowDiagram, path: str, axes: str | None = None) -> str:
    """Draw ``diagram`` (one panel per axis; default: the view's two in-plane axes) to ``path``.

    Arrows point to the guaranteed sliding direction, "o" means may stop, grey "x" is outside
    U_G. Returns the path written.
    """
    if not isinstance(diagram, ForceFlowDiagram):
        raise InputError("diagram", diagram, "a ForceFlowDiagram")
    names = PLANE_AXES[diagram.view] if axes is None else tuple(axes)
    if not names or any(a not in "xyz" for a in names):
        raise InputError("axes", axes, 'letters of "xyz"')
    matplotlib = require("matplotlib", "plot", "plotting")
    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    fig, axs = plt.subplots(1, len(names), figsize=(4.2 * len(names), 4.4), squeeze=False)
    for ax, a in zip(axs[0], names, strict=True):
        _draw(ax, diagram, a)
    prm = diagram.parameters
    label = diagram.object if diagram.object == "sphere" else f"tsuzumi r = {prm.get('r')} m"
    fig.suptitle(
        f"{label}, R = {prm.get('R')} m, {diagram.view} view; transition "
        f"{'stable' if diagram.transition_stable else 'not guaranteed'}"
    )
    fig.tight_layout()
    fmt = figure_format(path)
    try:
        atomic_write(path, lambda tmp: fig.savefig(tmp, format=fmt, dpi=110))
    finally:
        plt.close(fig)
    return path
