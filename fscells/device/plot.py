"""mu_jam against the opening per node, the FS-cell shaded (the ``plot`` extra, matplotlib).

Like the x-sweep of the FS-cell paper's Fig. 4 example: for each node of the graph the curve
mu_jam(phi) over its baseline; below the curve (mu < mu_jam) the closing squeeze is first-order
stable without jamming (shaded), the dashed line is the graph's mu. matplotlib is imported inside
the function; without it :func:`quasistatic.extras.require` raises the error naming the extra.
"""

from __future__ import annotations

import math
from typing import Any

from quasistatic.extras import require
from quasistatic.files import atomic_write, figure_format

from .annotate import SqueezeGraph

__all__ = ["plot_squeeze_graph"]


def plot_squeeze_graph(g: SqueezeGraph, path: str) -> None:
    """Draw ``g``'s mu_jam curves into ``path`` (PNG, PDF, SVG: by the file's extension)."""
    Figure = require("matplotlib.figure", "plot", "--plot").Figure
    n = max(len(g.squeeze), 1)
    cols = min(4, n)
    rows = math.ceil(n / cols)
    fig = Figure(figsize=(3.2 * cols, 2.4 * rows), layout="constrained")
    axes: Any = fig.subplots(rows, cols, squeeze=False)
    top = max([v for sq in g.squeeze for _, v in sq.mu_jam if v is not None] + [g.mu, 1e-3])
    for ax, sq in zip(axes.flat, g.squeeze, strict=False):
        phi = [p for p, _ in sq.mu_jam]
        mj = [float("nan") if v is None else v for _, v in sq.mu_jam]
        ax.fill_between(phi, 0.0, mj, color="tab:green", alpha=0.3, lw=0,
                        label="FS-cell (mu < mu_jam)")
        ax.plot(phi, mj, color="tab:green", lw=1.5)
        ax.axhline(g.mu, color="k", ls="--", lw=0.8, label=f"mu = {g.mu:g}")
        for lo, hi in sq.fs_openings:
            ax.axvspan(lo, hi, color="tab:blue", alpha=0.08)
        ax.set_xlim(0.0, math.pi)
        ax.set_ylim(0.0, 1.05 * top)
        ax.set_title(str(sq.node), fontsize=9)
        ax.set_xlabel("opening phi (rad)", fontsize=8)
        ax.set_ylabel("mu_jam", fontsize=8)
        ax.tick_params(labelsize=7)
    for ax in list(axes.flat)[len(g.squeeze):]:
        ax.set_visible(False)
    axes.flat[0].legend(fontsize=7, loc="upper left")
    fig.suptitle(f"mu_jam of closing squeezes: {g.graph.part_name}", fontsize=10)

    def write(p: str) -> None:
        fig.savefig(p, format=figure_format(path))

    atomic_write(path, write)
