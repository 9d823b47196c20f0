r"""Force-flow diagrams (Definition 3 of the enveloping-grasp paper).

At every point :math:`p_G` of a grid of centre-of-gravity positions, and for each axis
:math:`x \in \{x, y, z\}` of the hand frame, Theorem 1 (:mod:`fscells.grasp.sliding`) gives
:math:`\{f^{min}\}^{min}` and :math:`\{f^{max}\}^{max}` of the resultant force along the axis:

(i)  if :math:`\{f^{min}\}^{min}\{f^{max}\}^{max} > 0`, an arrow at :math:`p_G` pointing to
     :math:`\mathrm{sgn}\{f^{min}\}^{min}` along the axis (``flow = +1`` or ``-1``);
(ii) otherwise an "o" (``flow = 0``): the object may stop.

Frame (hand frame, metres): z along the hand's axis *toward the palm*, the axis through the
origin, which is the nominal CG (see :mod:`fscells.grasp.envelope` for the sketch); x across the
fingers (the thumb on the -x side), y along the object's axis of symmetry. The *top view* is
the plane z = 0 seen from the palm (grid over x, y), the *side view* the plane y = 0 (grid over
x, z). Grid points run over ``linspace(-extent, extent, grid)`` in both coordinates, the second
coordinate (y or z) outermost.

``min``/``max`` are ``null`` in JSON when unbounded (the command admits arbitrarily large
internal forces along the axis) or when the CG is outside :math:`U_G` (the command cannot keep
every link in contact there; then ``flow`` is 0 on every axis).

``transition_stable`` is Definition 2 (:mod:`fscells.grasp.transition`) on coaxial virtual pipes of
radii ``extent * k / 4`` (k = 1..4) from ``z = -extent`` to ``z = +extent`` (toward the palm):
true iff one of them is stable. It is a property of the grasp, the same for both views.

>>> ff = force_flow(object="tsuzumi", R=0.2, r=0.1, grid=3, view="top", transition=False)
>>> sorted(ff.to_dict()), [p.flow["y"] for p in ff.points][::3]
(['object', 'parameters', 'points', 'transition_stable', 'view'], [1, 0, -1])
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from quasistatic.errors import InputError

from .envelope import AxisymmetricObject, EnvelopingGrasp, _positive, sphere, tsuzumi
from .grasp import wrench_dimension
from .sliding import METHODS, bounds_many, bounds_stacked, combine_orientations, verdict_sign
from .transition import TransitionResult, find_stable_pipe

__all__ = [
    "AXES",
    "VIEWS",
    "ForceFlowPoint",
    "ForceFlowDiagram",
    "force_flow",
    "force_flow_model",
    "grid_positions",
    "MAX_GRID",
    "MAX_CONE_EDGES",
]

AXES = ("x", "y", "z")
VIEWS = ("top", "side")


def _finite_or_none(v: float) -> float | None:
    return float(v) if np.isfinite(v) else None


@dataclass(frozen=True)
class ForceFlowPoint:
    """The force flow at one CG: ``flow[axis]`` in {-1, 0, +1}, and the bounds it came from."""

    position: tuple[float, ...]
    flow: dict[str, int]
    minimum: dict[str, float]
    maximum: dict[str, float]

    @property
    def feasible(self) -> bool:
        return not any(np.isnan(v) for v in self.minimum.values())

    def to_dict(self) -> dict[str, Any]:
        return {
            "position": list(self.position),
            "flow": dict(self.flow),
            "min": {a: _finite_or_none(v) for a, v in self.minimum.items()},
            "max": {a: _finite_or_none(v) for a, v in self.maximum.items()},
        }


@dataclass(frozen=True)
class ForceFlowDiagram:
    """A force-flow diagram; :meth:`to_dict` is the issue's JSON contract exactly."""

    object: str
    view: str
    points: tuple[ForceFlowPoint, ...]
    transition_stable: bool
    grid: int = 0
    extent: float = 0.0
    parameters: dict[str, Any] = field(default_factory=dict)
    transition: TransitionResult | None = None

    def flows(self, axis: str) -> np.ndarray:
        """``(grid, grid)`` array of the flow along ``axis``: entry ``[i, j]`` is the point with
        x = ``c[j]`` and the second coordinate (y top view, z side view) = ``c[i]``,
        ``c = linspace(-extent, extent, grid)``; row 0 is the most negative one (the text
        report prints the rows the other way up)."""
        if axis not in AXES:
            raise InputError("axis", axis, f"one of {AXES}")
        return np.array([p.flow[axis] for p in self.points]).reshape(self.grid, self.grid)

    def to_dict(self) -> dict[str, Any]:
        return {
            "object": self.object,
            "view": self.view,
            "points": [p.to_dict() for p in self.points],
            "transition_stable": bool(self.transition_stable),
            "parameters": {**self.parameters, "object": self.object, "view": self.view,
                           "grid": self.grid, "extent": self.extent},
        }


#: Most grid points per side of a diagram (MAX_GRID**2 = 160,801 CG positions, a few minutes of
#: LPs on two cores; the paper's diagrams use 21).
MAX_GRID = 401

#: Most edges L of each polyhedral friction cone (the LPs grow linearly in L; the paper uses 8,
#: and 64 edges approximate the circular cone to 0.1 % of its radius).
MAX_CONE_EDGES = 64


def _grid(grid: Any) -> int:
    if isinstance(grid, bool):
        raise InputError("grid", grid, "an odd positive integer")
    try:
        n = int(grid)
    except (TypeError, ValueError, OverflowError) as err:
        raise InputError("grid", grid, "an odd positive integer") from err
    if n != grid or n < 1 or n % 2 == 0:
        raise InputError("grid", grid, "an odd positive integer (the origin is a grid point)")
    if n > MAX_GRID:
        raise InputError("grid", grid, f"at most {MAX_GRID} points per side (MAX_GRID)")
    return n


def _hand_options(hand: Any) -> dict[str, Any]:
    """The ``hand`` keyword options, with the cone's ``edges`` within :data:`MAX_CONE_EDGES`."""
    if hand is None:
        return {}
    if not isinstance(hand, dict):
        raise InputError("hand", hand, "a dict of EnvelopingGrasp options")
    edges = hand.get("edges")
    if (isinstance(edges, int) and not isinstance(edges, bool) and edges > MAX_CONE_EDGES):
        raise InputError("edges", edges, f"at most {MAX_CONE_EDGES} cone edges (MAX_CONE_EDGES)")
    return dict(hand)


def grid_positions(view: str, grid: int, extent: float) -> np.ndarray:
    """``(grid**2, 3)`` CG positions of a view (second coordinate outermost)."""
    if view not in VIEWS:
        raise InputError("view", view, '"top" or "side"')
    n = _grid(grid)
    if not np.isfinite(extent) or extent <= 0:
        raise InputError("extent", extent, "a positive half-width (m)")
    c = np.linspace(-extent, extent, n) if n > 1 else np.zeros(1)
    out = []
    for v in c:
        for u in c:
            out.append((u, v, 0.0) if view == "top" else (u, 0.0, v))
    return np.array(out, dtype=float)


def force_flow_model(
    model: Any,
    positions: Any,
    method: str = "exact",
) -> list[ForceFlowPoint]:
    r"""Definition 3 at each CG of ``positions`` for any model with ``configurations(cg)``,
    ``torques`` and ``gravity`` (e.g. :class:`fscells.grasp.transition.GraspModel`)."""
    if method not in METHODS:
        raise InputError("method", method, f"one of {METHODS}")
    P = np.asarray(positions, dtype=float).reshape(-1, 3)
    tau = np.asarray(model.torques, dtype=float).reshape(-1)
    g = np.asarray(model.gravity, dtype=float)
    if hasattr(model, "configure_batch") and method != "cvxpy":
        return _force_flow_batch(model, P, tau, g, method)
    probs, owner = [], []
    for s, pos in enumerate(P):
        for h in model.configurations(pos):
            gw = np.zeros(wrench_dimension(h.dimension))
            gw[: h.dimension] = g
            probs.append((h.torque_map(), h.wrench_map(pos), h.check_torques(tau), gw))
            owner.append(s)
    U = np.hstack([np.eye(3), np.zeros((3, 3))])
    if probs:
        mins, maxs, feas = bounds_many(probs, U, method)
    else:
        mins = maxs = np.zeros((0, 3))
        feas = np.zeros(0, dtype=bool)
    owner_a = np.array(owner, dtype=int)
    scale = float(np.linalg.norm(g))
    out = []
    for s, pos in enumerate(P):
        sel = owner_a == s
        if sel.any():
            lo, hi = combine_orientations(mins[sel], maxs[sel], feas[sel])
        else:
            lo = hi = np.full(3, np.nan)
        flow = {a: verdict_sign(lo[j], hi[j], scale) for j, a in enumerate(AXES)}
        out.append(
            ForceFlowPoint(
                tuple(float(v) for v in pos),
                flow,
                {a: float(lo[j]) for j, a in enumerate(AXES)},
                {a: float(hi[j]) for j, a in enumerate(AXES)},
            )
        )
    return out


def _points(P: np.ndarray, lo: np.ndarray, hi: np.ndarray, scale: float) -> list[ForceFlowPoint]:
    out = []
    for s, pos in enumerate(P):
        out.append(
            ForceFlowPoint(
                tuple(float(v) for v in pos),
                {a: verdict_sign(lo[s, j], hi[s, j], scale) for j, a in enumerate(AXES)},
                {a: float(lo[s, j]) for j, a in enumerate(AXES)},
                {a: float(hi[s, j]) for j, a in enumerate(AXES)},
            )
        )
    return out


def _force_flow_batch(model: Any, P: np.ndarray, tau: np.ndarray, g: np.ndarray, method: str):
    """The vectorized path for models with ``configure_batch`` (one configuration per CG)."""
    ok, A, W = model.configure_batch(P)
    U = np.hstack([np.eye(3), np.zeros((3, 3))])
    g6 = np.concatenate([g, np.zeros(3)])
    lo = np.full((len(P), 3), np.nan)
    hi = lo.copy()
    if ok.any():
        mins, maxs, _ = bounds_stacked(A[ok], W[ok], tau, g6, U, method)
        lo[ok], hi[ok] = mins, maxs
    return _points(P, lo, hi, float(np.linalg.norm(g)))


def force_flow(
    object: Any = "sphere",  # noqa: A002 -- the issue's keyword
    R: float = 0.2,
    r: float | None = None,
    grid: int = 21,
    view: str = "top",
    *,
    extent: float | None = None,
    method: str = "exact",
    transition: bool = True,
    hand: dict[str, Any] | None = None,
) -> ForceFlowDiagram:
    r"""The force-flow diagram of the paper's example (Figs. 8, 10-12).

    Parameters
    ----------
    object:
        ``"sphere"`` (radius ``R``) or ``"tsuzumi"`` (end radius ``R``, waist ``r``), or an
        :class:`~fscells.grasp.envelope.AxisymmetricObject`.
    R, r:
        Radii (m), positive; ``r`` defaults to ``R`` (the cylinder) and is unused by the sphere.
    grid:
        Odd number of grid points per side (the origin is always a grid point).
    view:
        ``"top"`` (plane z = 0, grid over x, y) or ``"side"`` (plane y = 0, grid over x, z).
    extent:
        Half-width of the grid (m); default ``R / 2``.
    method:
        LP route: ``"exact"`` (vectorized), ``"clarabel"`` or ``"cvxpy"``.
    transition:
        Whether to evaluate ``transition_stable`` (Definition 2); ``False`` reports ``False``.
    hand:
        Keyword options of :class:`~fscells.grasp.envelope.EnvelopingGrasp` (``link_length``,
        ``spacing``, ``torques``, ``edges``, ``alpha``, ``weight`` ...).
    """
    Rv = _positive(R, "R")
    rv = Rv if r is None else _positive(r, "r")
    if isinstance(object, AxisymmetricObject):
        obj = object
    elif object == "sphere":
        obj = sphere(Rv)
    elif object == "tsuzumi":
        obj = tsuzumi(Rv, rv)
    else:
        raise InputError("object", object, '"sphere" or "tsuzumi"')
    if view not in VIEWS:
        raise InputError("view", view, '"top" or "side"')
    n = _grid(grid)
    e = obj.R / 2 if extent is None else _positive(extent, "extent")
    if method not in METHODS:
        raise InputError("method", method, f"one of {METHODS}")
    model = EnvelopingGrasp(obj, **_hand_options(hand))
    points = force_flow_model(model, grid_positions(view, n, e), method)
    found = None
    if transition:
        radii = [e * k / 4 for k in range(1, 5)]
        found, _ = find_stable_pipe(model, radii, -e, e, method=method)
    params = {
        "shape": obj.shape,
        "R": obj.R,
        "r": obj.r,
        "half_length": obj.half_length,
        "link_length": model.link_length,
        "spacing": model.spacing,
        "palm_height": model.palm_height,
        "alpha": model.alpha,
        "edges": model.edges,
        "torques": model.torques.tolist(),
        "weight": model.weight,
    }
    return ForceFlowDiagram(
        obj.kind, view, tuple(points), found is not None, n, e, params, found
    )
