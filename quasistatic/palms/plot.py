r"""Pictures (the ``plot`` extra): U(theta), region shadows, the graph, plan and homing strips.

matplotlib is imported inside each function (never at import time) and only its object API is
used (``matplotlib.figure.Figure``), so no GUI backend is needed. Every function writes its
figure to ``path`` through :func:`quasistatic.cli.framework.atomic_write` (the format follows the
file's extension) and returns the path.

Frames: world frame, gravity -y, angles ccw; the cone's hinge at the origin, the left palm along
the direction :math:`\pi/2 + \phi/2 + \beta`, the right palm along :math:`\pi/2 - \phi/2 + \beta`
(Sec. 3.1 of the thesis).

* :func:`plot_potential` -- :math:`U(\theta)` at fixed :math:`(\phi, \beta)` (Fig. 3.3);
* :func:`plot_region_shadows` -- the shadows of the stable equivalence regions in the
  :math:`(\phi, \beta)` plane (Fig. 3.6);
* :func:`plot_graph` -- the transition graph, left-palm states left, right-palm states right,
  sliding transfers dashed (Fig. 3.8, 7.7);
* :func:`plot_plan` -- a plan as a strip of snapshots of palms and part (Fig. 3.9);
* :func:`plot_homing` -- a homing sequence as a strip of state sets (Ch. 5).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from ..extras import require
from ..files import atomic_write, figure_format
from ..part import Part
from .graph import Node, TransitionGraph
from .plan import Plan

__all__ = [
    "plot_potential",
    "plot_region_shadows",
    "plot_graph",
    "graph_figure",
    "plot_plan",
    "plot_homing",
    "homing_columns",
    "resting_pose",
    "palm_directions",
]

#: Palms are drawn this many part sizes long (the model's palms are infinite).
PALM_DRAW_LENGTH = 2.2


def _figure(width: float, height: float) -> Any:
    require("matplotlib", "plot", "plotting")
    from matplotlib.figure import Figure

    return Figure(figsize=(width, height), dpi=100)


def _save(fig: Any, path: str) -> str:
    ext = figure_format(path)

    def write(tmp: str) -> None:
        fig.savefig(tmp, format=ext, bbox_inches="tight")

    atomic_write(path, write)
    return path


def palm_directions(phi: float, beta: float) -> tuple[np.ndarray, np.ndarray]:
    """Unit vectors along the left and right palms (rays from the hinge), world frame."""
    a_l = math.pi / 2 + phi / 2 + beta
    a_r = math.pi / 2 - phi / 2 + beta
    return np.array([math.cos(a_l), math.sin(a_l)]), np.array([math.cos(a_r), math.sin(a_r)])


def resting_pose(part: Part, node: Node, phi: float, beta: float) -> np.ndarray:
    """Hull vertices (world frame) of the part resting on ``node`` at cone ``(phi, beta)``.

    The edge lies flat on its palm and the part touches the other palm: the two-palm contact
    pose of Sec. 3.1 (:func:`quasistatic.palms.manipulator.contact_pose` at the edge's resting
    orientation).
    """
    from .manipulator import contact_pose, resting_orientation

    theta = resting_orientation(part, node.edge, node.palm, phi, beta)
    return np.asarray(contact_pose(part, theta, phi, beta).vertices, dtype=float)


# ---------------------------------------------------------------------------------- U(theta)
def plot_potential(part: Part, phi: float, beta: float, path: str, *,
                   samples: int = 721) -> str:
    r"""Potential energy :math:`U(\theta)` of the part in the cone at fixed :math:`(\phi, \beta)`.

    Uses :func:`quasistatic.palms.energy.potential_energy` on :math:`\theta \in [0, 2\pi)`; U is
    the CG height for unit weight (Fig. 3.3).
    """
    from .energy import potential_energy

    theta = np.linspace(0.0, 2 * math.pi, samples)
    u = np.array([float(potential_energy(part, float(t), phi, beta)) for t in theta])
    fig = _figure(7.0, 3.2)
    ax = fig.add_subplot(1, 1, 1)
    ax.plot(theta, u, color="tab:blue")
    inner = (u[1:-1] < u[:-2]) & (u[1:-1] < u[2:])
    ax.plot(theta[1:-1][inner], u[1:-1][inner], "v", color="tab:green", label="stable")
    outer = (u[1:-1] > u[:-2]) & (u[1:-1] > u[2:])
    ax.plot(theta[1:-1][outer], u[1:-1][outer], "^", color="tab:red", label="unstable")
    ax.set_xlabel(r"part orientation $\theta$ (rad)")
    ax.set_ylabel(r"$U(\theta)$ (CG height, unit weight)")
    ax.set_title(f"{part.name}: potential energy at opening {phi:.3f}, tilt {beta:+.3f}")
    ax.legend(loc="best", fontsize=8)
    return _save(fig, path)


# ---------------------------------------------------------------------------------- shadows
def plot_region_shadows(part: Part, path: str, *, resolution: int = 120,
                        states: Sequence[Node] | None = None) -> str:
    r"""Shadows of the stable equivalence regions in the :math:`(\phi, \beta)` plane (Fig. 3.6).

    One panel per state (rows: left palm, right palm; columns: stable edges). Per opening the
    region's tilt interval comes from :func:`quasistatic.palms.regions.region_shadow`
    (``resolution`` openings in :math:`(0, \pi]`); the triangle of valid cones
    :math:`|\beta| \le (\pi - \phi)/2` (eq. 3.4) is dashed, the region's baseline (its palm
    horizontal) is the dotted side. """
    from .regions import region_shadow

    if states is None:
        states = [Node(i, p) for i in part.stable_edges for p in ("left", "right")]
    edges = sorted({s.edge for s in states})
    cols = len(edges)
    fig = _figure(2.2 * cols + 0.6, 4.4)
    colours = {"left": "tab:blue", "right": "tab:orange"}
    edge_phi = np.linspace(0, math.pi, 50)
    for s in states:
        r, c = (0 if s.palm == "left" else 1), edges.index(s.edge)
        ax = fig.add_subplot(2, cols, r * cols + c + 1)
        sh = region_shadow(part, s.edge, s.palm, samples=resolution)
        phi = np.array(sh.openings)
        ok = np.array([lo is not None and hi is not None
                       for lo, hi in zip(sh.lo, sh.hi, strict=True)])
        lo = np.array([np.nan if v is None else v for v in sh.lo], dtype=float)
        hi = np.array([np.nan if v is None else v for v in sh.hi], dtype=float)
        ax.fill_between(phi, lo, hi, where=ok, color=colours[s.palm], alpha=0.45, lw=0)
        ax.plot(edge_phi, (math.pi - edge_phi) / 2, "k--", lw=0.6)
        ax.plot(edge_phi, -(math.pi - edge_phi) / 2, "k--", lw=0.6)
        ax.set_title(f"edge {s.edge}, {s.palm} palm", fontsize=7)
        ax.set_xlim(0, math.pi)
        ax.set_ylim(-math.pi / 2, math.pi / 2)
        ax.tick_params(labelsize=6)
        if r == 1:
            ax.set_xlabel(r"opening $\phi$", fontsize=7)
        if c == 0:
            ax.set_ylabel(r"tilt $\beta$", fontsize=7)
    fig.suptitle(f"{part.name}: equivalence region shadows", fontsize=9)
    return _save(fig, path)


# ---------------------------------------------------------------------------------- graph
def _colours(n: int) -> list[Any]:
    require("matplotlib", "plot", "plotting")
    from matplotlib import colormaps

    cmap = colormaps["tab10" if n <= 10 else "tab20"]
    return [cmap(k % cmap.N) for k in range(max(n, 1))]


#: Curvature of the graph's arcs (matplotlib ``arc3`` rad): an arc and its reverse bow apart.
ARC_CURVATURE = 0.12
#: Where an arc's opening label sits along it, from its source (so an arc and its reverse,
#: labelled near their own sources, never share a place).
LABEL_AT = 0.28
#: Smallest distance between two opening labels, in data units (columns are 1 apart, rows 1).
LABEL_SPACING = (0.16, 0.11)


def _arc_point(p0: tuple[float, float], p1: tuple[float, float], t: float) -> tuple[float, float]:
    """The point at parameter ``t`` of matplotlib's ``arc3`` curve from ``p0`` to ``p1``.

    ``arc3,rad=r`` is the quadratic Bezier curve whose control point is the chord's midpoint
    moved by ``r`` times the chord length to the chord's right, i.e. by ``r (dy, -dx)``.
    """
    (x0, y0), (x1, y1) = p0, p1
    cx = 0.5 * (x0 + x1) + ARC_CURVATURE * (y1 - y0)
    cy = 0.5 * (y0 + y1) - ARC_CURVATURE * (x1 - x0)
    u = 1.0 - t
    return (u * u * x0 + 2 * u * t * cx + t * t * x1, u * u * y0 + 2 * u * t * cy + t * t * y1)


def _spread_labels(points: list[tuple[float, float]]) -> list[tuple[float, float]]:
    """Move label positions apart (greedily, vertically) until no two are closer than
    :data:`LABEL_SPACING` in both coordinates."""
    placed: list[tuple[float, float]] = []
    dx, dy = LABEL_SPACING
    for x, y in points:
        k = 0
        cand = (x, y)
        while any(abs(cand[0] - px) < dx and abs(cand[1] - py) < dy for px, py in placed):
            k += 1
            cand = (x, y + dy * ((k + 1) // 2) * (1 if k % 2 else -1))
        placed.append(cand)
    return placed


def graph_figure(graph: TransitionGraph, *, label_openings: bool | None = None) -> Any:
    """The matplotlib ``Figure`` of :func:`plot_graph` (to adjust or embed it yourself)."""
    require("matplotlib", "plot", "plotting")
    from matplotlib.lines import Line2D

    states = graph.states
    edges = sorted({s.edge for s in states})
    row = {e: k for k, e in enumerate(edges)}
    pos = {s: (0.0 if s.palm == "left" else 1.0, -float(row[s.edge])) for s in states}
    comp_of = {n: k for k, c in enumerate(graph.components) for n in c}
    unstable = {n.node for n in graph.nodes if n.frictionally_unstable}
    cols = _colours(len(graph.components))
    if label_openings is None:
        label_openings = len(graph.arcs) <= 16
    fig = _figure(5.5, 1.4 + 0.9 * max(len(edges), 1))
    ax = fig.add_subplot(1, 1, 1)
    labels, anchors = [], []
    for a in graph.arcs:
        p0, p1 = pos[a.source], pos[a.target]
        ax.annotate("", xy=p1, xytext=p0,
                    arrowprops=dict(arrowstyle="-|>", lw=0.9, shrinkA=11, shrinkB=11,
                                    connectionstyle=f"arc3,rad={ARC_CURVATURE}",
                                    linestyle="--" if a.sliding_transfer else "-",
                                    color="0.35"))
        if label_openings:
            labels.append(", ".join(f"{lo:.2f}-{hi:.2f}" for lo, hi in a.openings))
            anchors.append(_arc_point(p0, p1, LABEL_AT))
    for text, (x, y) in zip(labels, _spread_labels(anchors), strict=True):
        ax.text(x, y, text, fontsize=6, ha="center", va="center", color="0.2", zorder=5,
                bbox=dict(boxstyle="round,pad=0.1", fc="white", ec="none", alpha=0.85))
    for s, (x, y) in pos.items():
        bad = s in unstable
        ax.scatter([x], [y], s=420, color=cols[comp_of.get(s, 0)], zorder=3,
                   edgecolors="red" if bad else "k", linewidths=2.5 if bad else 1.0)
        ax.text(x, y, f"e{s.edge}", ha="center", va="center", fontsize=8, zorder=4)
    handles = [Line2D([], [], color="0.35", lw=0.9, label="pure tilt")]
    if any(a.sliding_transfer for a in graph.arcs):
        handles.append(Line2D([], [], color="0.35", lw=0.9, linestyle="--",
                              label="sliding transfer across the hinge"))
    if graph.mu is not None:
        handles.append(Line2D([], [], marker="o", linestyle="", markersize=9, color="white",
                              markeredgecolor="red", markeredgewidth=2.0,
                              label=f"frictionally unstable at mu = {graph.mu:g} "
                                    f"({len(unstable)} of {len(graph.nodes)})"))
    if label_openings and graph.arcs:
        handles.append(Line2D([], [], linestyle="", label="labels: openings (rad) of each arc"))
    ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.04), ncol=2,
              fontsize=6, frameon=False)
    ax.set_xlim(-0.4, 1.4)
    ax.set_ylim(-len(edges) + 0.4, 0.6)
    ax.set_xticks([0, 1], ["left palm", "right palm"])
    ax.set_yticks([])
    for side in ("top", "right", "left"):
        ax.spines[side].set_visible(False)
    verdict = "orientable" if graph.orientable else f"{len(graph.components)} components"
    lim = "" if graph.sliding_transfer else ", no sliding transfers"
    ax.set_title(f"{graph.part_name}: transition graph ({verdict}{lim})", fontsize=9)
    return fig


def plot_graph(graph: TransitionGraph, path: str, *, label_openings: bool | None = None) -> str:
    """Draw the transition graph: left-palm states in the left column, right-palm states right.

    Arcs are arrows (cw tilts from the left column, ccw from the right), labelled with their
    opening intervals near their source (labels moved apart where they would overlap; by default
    only for graphs of at most 16 arcs); sliding transfers are dashed, as in Fig. 3.8 and 7.7.
    Node colours mark the strongly connected components; a red ring marks a frictionally
    unstable state (Def. 4.1) when the graph was built with ``mu``. A legend explains the arcs
    and rings. Returns the path written.
    """
    return _save(graph_figure(graph, label_openings=label_openings), path)


# ---------------------------------------------------------------------------------- plan
def plan_snapshots(part: Part, plan: Plan) -> list[tuple[Node, tuple[float, float], str]]:
    """(state, control point, caption) at the start and after every step of ``plan``."""
    if not plan.found or not plan.path:
        return []
    node = plan.path[0]
    k = 0
    ctrl = plan.controls
    if not ctrl:
        return [(node, (math.pi / 2, (math.pi / 4) * (1 if node.palm == "left" else -1)),
                 f"start = goal {node}")]
    out = [(node, ctrl[0], f"start {node}")]
    for step in plan.steps:
        if step.motion == "tilt":
            k += 1
            node = plan.path[k]
        out.append((node, step.end, f"{step.motion} -> {node}"))
    return out


def plot_plan(part: Part, plan: Plan, path: str) -> str:
    """A plan as a strip of snapshots (Fig. 3.9): palms and part after each motion."""
    snaps = plan_snapshots(part, plan)
    if not snaps:
        raise ValueError(f"plot_plan: no plan to draw ({plan.reason})")
    n = len(snaps)
    fig = _figure(2.1 * n, 2.6)
    length = PALM_DRAW_LENGTH * part.size
    for k, (node, (phi, beta), caption) in enumerate(snaps):
        ax = fig.add_subplot(1, n, k + 1)
        u_l, u_r = palm_directions(phi, beta)
        for u, name in ((u_l, "left"), (u_r, "right")):
            ax.plot([0, length * u[0]], [0, length * u[1]], color="k",
                    lw=2.5 if name == node.palm else 1.2)
        poly = resting_pose(part, node, phi, beta)
        ax.fill(poly[:, 0], poly[:, 1], color="tab:orange", alpha=0.6, ec="k", lw=0.8)
        i0 = node.edge  # edge i joins hull vertices i and i+1
        ax.plot(poly[[i0, (i0 + 1) % len(poly)], 0], poly[[i0, (i0 + 1) % len(poly)], 1],
                color="tab:red", lw=2.5)
        ax.set_aspect("equal")
        ax.set_xlim(-length, length)
        ax.set_ylim(-0.3 * length, 1.05 * length)
        ax.axis("off")
        ax.set_title(f"{caption}\n$\\phi$={phi:.2f} $\\beta$={beta:+.2f}", fontsize=7)
    fig.suptitle(f"{part.name}: plan " + " -> ".join(str(s) for s in plan.path), fontsize=9)
    return _save(fig, path)


# ---------------------------------------------------------------------------------- homing
def homing_columns(homing: Any) -> list[tuple[str, tuple[Node, ...]]]:
    """(caption, states) of each column of :func:`plot_homing`: the starts, then the set after
    every motion."""
    cols = [("start: any state", tuple(homing.starts))]
    for k, (mo, ss) in enumerate(zip(homing.motions, homing.state_sets, strict=True), 1):
        cols.append((f"{k}. {mo.tilt} $\\phi$={mo.opening:.3f}", tuple(ss)))
    return cols


def plot_homing(part: Part, homing: Any, path: str) -> str:
    """A homing sequence as a strip of state sets (the thesis's figures of Ch. 5).

    Column 0 holds every start state, column k the states the part can be in after motion k
    (each drawn resting on its edge, left-palm states in blue, right-palm states in orange, the
    resting edge in red); the caption names the tilt and its opening.
    """
    if not homing.found:
        raise ValueError(f"plot_homing: no homing sequence to draw ({homing.reason})")
    cols = homing_columns(homing)
    rows = max(len(states) for _, states in cols)
    fig = _figure(1.9 * len(cols), 0.55 + 0.9 * rows)
    g = part.cg
    hv = part.hull_vertices
    size = part.size
    for c, (caption, states) in enumerate(cols):
        ax = fig.add_subplot(1, len(cols), c + 1)
        for r, node in enumerate(states):
            e = part.edges[node.edge]
            d = e.direction
            a = -math.atan2(float(d[1]), float(d[0]))
            rot = np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])
            w = (hv - g) @ rot.T
            w[:, 1] -= w[:, 1].min()
            w[:, 0] -= 0.5 * (w[:, 0].max() + w[:, 0].min())
            y0 = -1.4 * size * r
            colour = "tab:blue" if node.palm == "left" else "tab:orange"
            ax.fill(w[:, 0], w[:, 1] + y0, color=colour, alpha=0.55, ec="k", lw=0.6)
            i0, i1 = node.edge, (node.edge + 1) % len(w)
            ax.plot(w[[i0, i1], 0], w[[i0, i1], 1] + y0, color="tab:red", lw=2.0)
            ax.plot([-0.8 * size, 0.8 * size], [y0, y0], color="k", lw=0.8)
            ax.text(0.9 * size, y0 + 0.3 * size, str(node), fontsize=6, va="center")
        ax.set_aspect("equal")
        ax.set_xlim(-0.9 * size, 1.6 * size)
        ax.set_ylim(-1.4 * size * (rows - 1) - 0.2 * size, 1.2 * size)
        ax.axis("off")
        ax.set_title(caption, fontsize=7)
    final = ", ".join(str(n) for n in homing.final)
    fig.suptitle(f"{part.name}: homing to {{{final}}} (rotation group of order "
                 f"{homing.symmetry})", fontsize=9)
    return _save(fig, path)
