r"""Execute palm control sequences in the frictionless quasistatic model (energy descent).

Given a start node (the part resting on ``start_edge`` flat on ``start_palm``) and control points
:math:`(\phi_i, \beta_i)` joined by straight segments in the :math:`(\phi, \beta)` plane, the
executor steps along each segment in increments of at most ``step`` (rad, max-norm) and
re-settles the part after every increment:

1. while the part rests with one edge flat on a palm it moves with that palm: its orientation is
   set to that edge's breakpoint in the new cone (eqs. (3.1)-(3.3) of the thesis);
2. it then descends the potential :math:`U(\theta)` of the new cone to the local minimum of its
   basin (:func:`quasistatic.energy.descend`; frictionless, quasistatic, no kinetic energy).

In a four-point contact (two edges flat) step 1 is skipped and the part descends from where it
was. The executor knows nothing of Lemma 9, regions or the transition graph: it is the
independent check of plans and of :func:`quasistatic.tilt.tilt_outcome`.

With ``sliding_transfer=False`` the device has an obstruction at the hinge: an edge lying flat on
one palm with its end vertex at the hinge cannot slide across the hinge onto the other palm (the
motion of a sliding transfer, in which that edge's first vertex is on the left palm and its
second on the right); the part stays pressed against the hinge instead.

>>> import math
>>> from quasistatic.part import builtin_part
>>> res = execute(builtin_part("rectangle-3x2"), 0, "left",
...               [(1.5, (math.pi - 1.5) / 2), (1.5, -(math.pi - 1.5) / 2)])
>>> res.visited, res.final
(((0, 'left'), (1, 'right')), (1, 'right'))
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from .energy import _Cone, _descend, _flat_edges, _Geometry, _is_min, _resting
from .errors import InputError
from .manipulator import check_cone, check_palm
from .part import Part

__all__ = ["STEP", "ExecutionResult", "execute"]

#: Default largest increment (rad) along a control segment. A minimum moves by at most about one
#: increment between two re-settlings, so events are located to within ~0.01 rad; plans keep
#: openings >= ~0.05 rad from interval ends, well beyond that.
STEP = 0.01

_REST_TRACK_TOL = 1e-9  # orientation within this of a breakpoint: the part rests on that edge


@dataclass(frozen=True)
class ExecutionResult:
    """What the part did: visited resting nodes (consecutive duplicates removed) and final state.

    ``visited`` starts with the start node (or where the part settled if the start pose was not an
    equilibrium: ``start_stable`` False); ``final`` is the resting node at the last control point
    (None only if the part were left on two vertices, which a minimum never is). ``trajectory``
    lists ``(phi, beta, theta)`` after every increment.
    """

    start: tuple[int, str]
    controls: tuple[tuple[float, float], ...]
    visited: tuple[tuple[int, str] | None, ...]
    final: tuple[int, str] | None
    final_theta: float
    start_stable: bool
    sliding_transfer: bool
    trajectory: tuple[tuple[float, float, float], ...]

    def to_dict(self) -> dict[str, Any]:
        def node(n: tuple[int, str] | None) -> dict[str, Any] | None:
            return None if n is None else {"edge": n[0], "palm": n[1]}

        return {
            "start": node(self.start),
            "controls": [{"opening": p, "tilt": b} for p, b in self.controls],
            "visited": [node(n) for n in self.visited],
            "final": node(self.final),
            "final_theta": self.final_theta,
            "start_stable": self.start_stable,
            "sliding_transfer": self.sliding_transfer,
        }


def _controls(controls: Any) -> list[tuple[float, float]]:
    try:
        pts = [tuple(c) for c in controls]
    except TypeError as err:
        raise InputError("controls", controls, "a list of (opening, tilt) pairs") from err
    if not pts:
        raise InputError("controls", controls, "at least one (opening, tilt) control point")
    out = []
    for i, c in enumerate(pts):
        if len(c) != 2:
            raise InputError(f"controls[{i}]", c, "an (opening, tilt) pair")
        out.append(check_cone(c[0], c[1], f"controls[{i}]"))
    return out


def execute(part: Part, start_edge: Any, start_palm: Any, controls: Sequence[Any], *,
            sliding_transfer: bool = True, step: float = STEP) -> ExecutionResult:
    r"""Run the control polyline ``controls`` from ``(start_edge, start_palm)``.

    Parameters
    ----------
    part:
        The part.
    start_edge, start_palm:
        The part starts with that edge flat on that palm at the first control point.
    controls:
        :math:`(\phi, \beta)` points (rad), each with :math:`0 < \phi \le \pi`,
        :math:`|\beta| \le (\pi - \phi)/2`; consecutive points are joined by straight segments.
    sliding_transfer:
        False: edges may not bridge the hinge (see the module docstring).
    step:
        Largest increment along a segment (rad).
    """
    e0 = part.edge(start_edge).index
    p0 = check_palm(start_palm, "start_palm")
    pts = _controls(controls)
    if isinstance(step, bool) or not isinstance(step, (int, float)) or not 0 < step <= 0.5:
        raise InputError("step", step, "an increment in (0, 0.5] rad")
    geo = _Geometry(part)
    forbid = not sliding_transfer
    cone = _Cone(*pts[0])
    theta = cone.breakpoint(float(geo.alpha[e0]), p0)
    start_stable = _is_min(geo, cone, theta)
    theta = _descend(geo, cone, theta, forbid)
    node = _resting(geo, cone, theta, p0)
    visited: list[tuple[int, str] | None] = [node]
    traj = [(cone.phi, cone.beta, theta)]
    for (pa, ba), (pb, bb) in zip(pts[:-1], pts[1:], strict=True):
        n = max(1, math.ceil(max(abs(pb - pa), abs(bb - ba)) / step))
        for k in range(1, n + 1):
            t = k / n
            new = _Cone(pa + t * (pb - pa), ba + t * (bb - ba))
            flat = _flat_edges(geo, cone, theta, _REST_TRACK_TOL)
            edges = {f[0] for f in flat}
            if node is not None and len(edges) == 1:
                start = new.breakpoint(float(geo.alpha[node[0]]), node[1])
            else:
                start = theta
            cone = new
            theta = _descend(geo, cone, start, forbid)
            prefer = node[1] if node is not None else None
            node = _resting(geo, cone, theta, prefer)
            if node != visited[-1]:
                visited.append(node)
            traj.append((cone.phi, cone.beta, theta))
    return ExecutionResult((e0, p0), tuple(pts), tuple(visited), node, theta, start_stable,
                           bool(sliding_transfer), tuple(traj))
