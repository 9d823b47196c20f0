r"""Transition stability in a virtual pipe (Definitions 1 and 2 of the enveloping-grasp paper).

Definition 1 (reconstructed, ``notes/forceflow.md``): let :math:`\Sigma_p` be a frame whose
:math:`z_p` axis runs along the pipe toward the goal (here: the hand's z axis, toward the
palm). A *virtual pipe* :math:`S_G \subset U_G` is a straight circular pipe of radius
:math:`\rho_p` around that axis between the start section :math:`z_p = z_{ps}` and the goal
section :math:`z_p = z_{pg}`, inside :math:`U_G`, the set of CG positions at which the hand can
envelop the object (every link touching, Assumption 6) under the command.

Definition 2: the transition is stable in :math:`S_G` if, irrespective of the orientation of
the object (outer min over its configurations),

(i)  on the start cross-section :math:`z_p = z_{ps}`:
     :math:`\{(t^\top f_o)^{min}\}^{min} > 0` (``t``: unit vector of the :math:`z_p` axis
     toward the goal) -- the axial force is guaranteed to point to the goal;
(ii) on the boundary :math:`\|(x, y) - c\| = \rho_p`, :math:`z_{ps} \le z \le z_{pg}`:
     :math:`\{(n^\top f_o)^{min}\}^{min} > 0` (``n``: inward unit normal of the pipe) -- the
     object is guaranteed to be pushed back inside.

Both are the LPs of Theorem 1 (:mod:`fscells.grasp.sliding`) with the axis ``t`` or ``n``; the
continuum of CG positions is sampled (``rings`` x ``angles`` on the section, ``angles`` x
``heights`` on the boundary). ``sections="all"`` checks (i) on every sampled section, the other
reading of the garbled definition.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np

from quasistatic.errors import InputError
from quasistatic.numbers import whole_number

from .grasp import Hand
from .sliding import FORCE_TOL, METHODS, bounds_many, bounds_stacked, combine_orientations

__all__ = [
    "GraspModel",
    "VirtualPipe",
    "TransitionResult",
    "transition_stability",
    "find_stable_pipe",
]


class _Model(Protocol):
    @property
    def torques(self) -> Any: ...

    def configurations(self, cg: Any) -> list[Hand]: ...

    @property
    def gravity(self) -> np.ndarray: ...


@dataclass(frozen=True)
class GraspModel:
    """A user's grasp: ``configurations(cg) -> [Hand, ...]`` (empty outside U_G), torques, Mg."""

    configurations_fn: Callable[[np.ndarray], Sequence[Hand]]
    torques: Any
    weight: Any

    def configurations(self, cg: Any) -> list[Hand]:
        return list(self.configurations_fn(np.asarray(cg, dtype=float)))

    @property
    def gravity(self) -> np.ndarray:
        g = np.array(self.weight, dtype=float).reshape(-1)
        return np.array([0.0, 0.0, g[0]]) if g.shape == (1,) else g


@dataclass(frozen=True)
class VirtualPipe:
    """A straight circular pipe parallel to z: ``radius``, from ``z_start`` to ``z_goal``."""

    radius: float
    z_start: float
    z_goal: float
    center: tuple[float, float] = (0.0, 0.0)

    def __post_init__(self) -> None:
        if not np.isfinite(self.radius) or self.radius <= 0:
            raise InputError("pipe.radius", self.radius, "a positive radius (m)")
        if not (np.isfinite(self.z_start) and np.isfinite(self.z_goal)):
            raise InputError("pipe.z", (self.z_start, self.z_goal), "finite heights")
        if self.z_goal == self.z_start:
            raise InputError("pipe.z_goal", self.z_goal, "a goal section distinct from the start")

    @property
    def goal_sign(self) -> int:
        return 1 if self.z_goal > self.z_start else -1

    def to_dict(self) -> dict[str, Any]:
        return {
            "radius": self.radius,
            "z_start": self.z_start,
            "z_goal": self.z_goal,
            "center": list(self.center),
        }


@dataclass(frozen=True)
class TransitionResult:
    """Definition 2 on one pipe.

    ``axial_margin`` is the smallest :math:`\\{(t^\\top f_o)^{min}\\}^{min}` over the start
    section, ``inward_margin`` the smallest :math:`\\{(n^\\top f_o)^{min}\\}^{min}` over the
    boundary (nan when some sample is outside :math:`U_G`); ``failures`` lists up to ten sample
    CGs that violate a condition, with the condition's name.
    """

    pipe: VirtualPipe
    stable: bool
    start_ok: bool
    boundary_ok: bool
    inside: bool
    axial_margin: float
    inward_margin: float
    failures: tuple[tuple[str, tuple[float, ...]], ...]

    def to_dict(self) -> dict[str, Any]:
        return {
            "pipe": self.pipe.to_dict(),
            "stable": self.stable,
            "start_ok": self.start_ok,
            "boundary_ok": self.boundary_ok,
            "inside": self.inside,
            "axial_margin": self.axial_margin,
            "inward_margin": self.inward_margin,
            "failures": [{"condition": c, "position": list(p)} for c, p in self.failures],
        }


def _samples(pipe: VirtualPipe, rings: int, angles: int, heights: int, sections: str):
    cx, cy = pipe.center
    phis = 2 * np.pi * np.arange(angles) / angles
    t = np.array([0.0, 0.0, float(pipe.goal_sign)])
    zs = np.linspace(pipe.z_start, pipe.z_goal, heights)
    section_z = [pipe.z_start] if sections == "start" else list(zs)
    out = []  # (condition, position, direction)
    for z in section_z:
        out.append(("axial", np.array([cx, cy, z]), t))
        for k in range(1, rings + 1):
            rad = pipe.radius * k / rings
            for ph in phis:
                pos = np.array([cx + rad * np.cos(ph), cy + rad * np.sin(ph), z])
                out.append(("axial", pos, t))
    for z in zs:
        for ph in phis:
            pos = np.array([cx + pipe.radius * np.cos(ph), cy + pipe.radius * np.sin(ph), z])
            out.append(("inward", pos, -np.array([np.cos(ph), np.sin(ph), 0.0])))
    return out


def transition_stability(
    model: _Model,
    pipe: VirtualPipe,
    *,
    rings: int = 3,
    angles: int = 12,
    heights: int = 5,
    sections: str = "start",
    method: str = "exact",
) -> TransitionResult:
    r"""Definition 2 for ``model`` (``configurations(cg)``, ``torques``, ``gravity``) in ``pipe``.

    Parameters
    ----------
    model:
        E.g. :class:`fscells.grasp.envelope.EnvelopingGrasp` or :class:`GraspModel`.
    pipe:
        The virtual pipe :math:`S_G`.
    rings, angles, heights:
        Sampling of the start section (rings x angles, plus the centre) and of the boundary
        (angles x heights).
    sections:
        ``"start"`` (condition (i) on the start section) or ``"all"`` (on every sampled section).
    method:
        LP route of :func:`fscells.grasp.sliding.bounds_many`.
    """
    if not isinstance(pipe, VirtualPipe):
        raise InputError("pipe", pipe, "a VirtualPipe")
    if sections not in ("start", "all"):
        raise InputError("sections", sections, '"start" or "all"')
    if method not in METHODS:
        raise InputError("method", method, f"one of {METHODS}")
    rings = whole_number(rings, "rings", 1)
    angles = whole_number(angles, "angles", 3)
    heights = whole_number(heights, "heights", 2)
    samples = _samples(pipe, rings, angles, heights, sections)
    g6 = np.concatenate([np.asarray(model.gravity, dtype=float), np.zeros(3)])
    tau = np.asarray(model.torques, dtype=float).reshape(-1)
    if hasattr(model, "configure_batch"):  # one configuration per CG, vectorized
        pos = np.array([sm[1] for sm in samples])
        dirs6 = np.array([np.concatenate([sm[2], np.zeros(3)])[None, :] for sm in samples])
        ok, A, W = model.configure_batch(pos)
        mins = np.full((len(samples), 1), np.nan)
        maxs = mins.copy()
        if ok.any():
            mins[ok], maxs[ok], _ = bounds_stacked(A[ok], W[ok], tau, g6, dirs6[ok], method)
        feas = ~np.isnan(mins[:, 0])
        owner_a = np.arange(len(samples))
    else:
        probs, dirs, owner = [], [], []
        for s, (_, pos, u) in enumerate(samples):
            for h in model.configurations(pos):
                probs.append((h.torque_map(), h.wrench_map(pos), h.check_torques(tau), g6))
                dirs.append(np.concatenate([u, np.zeros(3)])[None, :])
                owner.append(s)
        owner_a = np.array(owner, dtype=int)
        if probs:
            mins, maxs, feas = bounds_many(probs, np.array(dirs), method)
        else:
            mins = maxs = np.zeros((0, 1))
            feas = np.zeros(0, dtype=bool)
    tol = FORCE_TOL * max(1.0, float(np.linalg.norm(g6)))
    values: dict[str, list[float]] = {"axial": [], "inward": []}
    ok = {"axial": True, "inward": True}
    inside = True
    failures: list[tuple[str, tuple[float, ...]]] = []
    for s, (cond, pos, _) in enumerate(samples):
        sel = owner_a == s
        lo, _ = combine_orientations(mins[sel], maxs[sel], feas[sel])
        value = float(lo[0]) if sel.any() else np.nan
        if np.isnan(value):
            inside = False
        good = bool(value > tol)
        values[cond].append(value)
        if not good:
            ok[cond] = False
            if len(failures) < 10:
                failures.append((cond, tuple(float(v) for v in pos)))
    worst = {c: (float(np.min(v)) if v else np.inf) for c, v in values.items()}  # nan wins
    stable = ok["axial"] and ok["inward"] and inside
    return TransitionResult(
        pipe, stable, ok["axial"], ok["inward"], inside, worst["axial"], worst["inward"],
        tuple(failures),
    )


def find_stable_pipe(
    model: _Model,
    radii: Sequence[float],
    z_start: float,
    z_goal: float,
    **options: Any,
) -> tuple[TransitionResult | None, tuple[TransitionResult, ...]]:
    """Try coaxial pipes of the given radii; return (the first stable one or None, all results)."""
    results = []
    for rad in radii:
        res = transition_stability(model, VirtualPipe(float(rad), z_start, z_goal), **options)
        results.append(res)
        if res.stable:
            return res, tuple(results)
    return None, tuple(results)
