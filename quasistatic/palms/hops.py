r"""The pure tilt as a chain of hops, and where a hop changes: the machinery of the exact partition.

A part resting on node n (any edge, either palm) stays until the exit end of n's region
interval, then descends the potential energy to the next node: one *hop*. Entered inside its
interval, a node's hop depends only on (node, opening, direction of the tilt), so the hops of
all 2m nodes are tabulated on :data:`HOP_GRID` openings per palm (:func:`_table_hops`, walked on
per-opening breakpoint tables, :func:`_walk_tables`) and every start node's outcome follows by
composition (:func:`_compose`). Each decision of a hop is the sign of a continuous condition of
the opening (:func:`_hop_state`, :func:`_slope_values`); inside a grid cell a hop changes only
where one of them changes sign or at a four-point contact, and :func:`_locate_by_roots` finds
those openings by the conditions' roots (:func:`_roots`). :func:`_hop_partitions` assembles the
partitions that :func:`quasistatic.palms.partition.tilt_partitions` returns; the derivation is
in ``notes/cone-manipulator.md``, sec. 10.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from itertools import chain
from typing import Any

import numpy as np

from ..part import Part
from .energy import ANGLE_TOL, REST_TOL
from .manipulator import BETA_TOL
from .partition import (
    _TWO_PI,
    LOCATE_TOL,
    SNAP_TOL,
    _Batch,
    _batched,
    _bp,
    _bp_data,
    _Cones,
    _descend,
    _exit_step,
    _free_sides,
    _half_opening,
    _keys,
    _multisect,
    _multisection,
    _next_edges,
    _nonneg_pair,
    _partitions,
    _resting,
    _stay,
    _stay_from,
    _stay_terms,
    _weights,
    _wrap,
    closed_form_openings,
    four_point_contacts,
)

__all__ = ["HOP_GRID", "FLICKER_WIDTH", "GRID_CLEARANCE"]

#: Hop values besides a node code: the part stays on its node to the end of the tilt; the hop
#: depends on more than (node, opening) (the part was not inside its region interval, or a
#: re-settling that did not move it): such openings are left to the full batched tilt.
_TERMINAL, _NONE, _UNSURE = -2, -1, -3


def _clamp(phis: np.ndarray) -> np.ndarray:
    from .tilt import FLAT_PHI_MARGIN, MIN_MODEL_OPENING

    phi = np.where(math.pi - phis <= FLAT_PHI_MARGIN, math.pi - FLAT_PHI_MARGIN, phis)
    return np.maximum(phi, MIN_MODEL_OPENING)


def _hops(b: _Batch, codes: np.ndarray, phi: np.ndarray, s: Any, forbid: bool
          ) -> tuple[np.ndarray, ...]:
    """One event of the tilt (direction ``s`` of beta) from node ``codes`` entered inside its
    region interval, at the (clamped) openings ``phi``: the region interval's exit end in closed
    form, then the descent of U just past it (the event loop of ``tilt._model_tilt``).

    Returns ``(next, crossed, entry, last, valid, lo, hi)``: the next node code (or
    ``_TERMINAL`` / ``_NONE`` / ``_UNSURE``), whether the descent slid an edge across the hinge,
    the tilt at which the next node is entered, whether that was the end of the tilt, and the
    node's region interval ``[lo, hi]`` (``valid`` False where it is empty).
    """
    valid, lo, hi = _stay(b, codes, phi, forbid)
    stays, nb, last = _exit_step(valid, lo, hi, 0.5 * (math.pi - phi), s)
    nxt = np.full(codes.size, _TERMINAL)
    nxt[~valid] = _UNSURE
    crossed = np.zeros(codes.size, dtype=bool)
    go = np.flatnonzero(valid & ~stays)
    if go.size:
        cg = _Cones(phi[go], nb[go])
        th, cr, ok = _descend(b, cg, _bp(b, cg, codes[go]), forbid)
        new = _resting(b, cg, th, codes[go] < b.m)
        new = np.where(new == codes[go], _UNSURE, new)
        new = np.where(ok, new, _UNSURE)
        nxt[go] = new
        crossed[go] = cr
    return nxt, crossed, nb, last, valid, lo, hi


#: Two breakpoints of one opening closer than this (rad) make the opening degenerate for the
#: tabulated walk (a four-point contact within reach of ANGLE_TOL, where the model merges
#: breakpoints and ties support vertices): its hops are left to the model's descent.
_COINCIDE_TOL = 16.0 * ANGLE_TOL


def _walk_tables(b: _Batch, phi: np.ndarray) -> dict[str, Any]:
    """Per opening (columns), the breakpoints of all 2m nodes and everything the descent of U
    decides with at them, independent of the tilt: the one-sided support derivatives on both
    palms, the next breakpoint each way, and whether the piece ahead each way is a sliding
    transfer (``energy._transfer_ahead``)."""
    m2, k = 2 * b.m, phi.size
    codes = np.repeat(np.arange(m2), k)
    ph = np.tile(phi, m2)
    th, dl_l, dr_l, dl_r, dr_r, kl_l, kr_l, kl_r, kr_r = (
        a.reshape(m2, k) for a in _bp_data(b, codes, ph))
    cols = np.arange(k)[None, :]
    order = np.argsort(th, axis=0, kind="stable")
    srt = np.take_along_axis(th, order, axis=0)
    gap = np.diff(np.vstack([srt, srt[:1] + _TWO_PI]), axis=0)
    degenerate = (gap <= _COINCIDE_TOL).any(axis=0)
    nxt_p = np.empty((m2, k), dtype=np.intp)
    nxt_m = np.empty((m2, k), dtype=np.intp)
    nxt_p[order, cols] = np.roll(order, -1, axis=0)
    nxt_m[order, cols] = np.roll(order, 1, axis=0)

    def flat(edge: np.ndarray, at: np.ndarray) -> np.ndarray:
        t = th[at, cols]
        return ((np.abs(_wrap(t - th[edge, cols])) <= REST_TOL)
                | (np.abs(_wrap(t - th[edge + b.m, cols])) <= REST_TOL))

    here = np.arange(m2)[:, None] + 0 * cols
    ta_p = (kr_r == (kr_l + 1) % b.m) & flat(kr_l, here) & flat(kr_l, nxt_p)
    ta_m = (kl_r == (kl_l + 1) % b.m) & flat(kl_l, here) & flat(kl_l, nxt_m)
    return {"th": th, "dl_l": dl_l, "dr_l": dr_l, "dl_r": dl_r, "dr_r": dr_r,
            "nxt_p": nxt_p, "nxt_m": nxt_m, "ta_p": ta_p, "ta_m": ta_m,
            "degenerate": degenerate}


def _table_hops(b: _Batch, phi: np.ndarray, s: float, forbid: bool,
                t: dict[str, Any] | None = None) -> tuple[np.ndarray, ...]:
    """:func:`_hops` of every node code (rows) at every opening of ``phi`` (columns), the
    descent walked on :func:`_walk_tables` (one gather per breakpoint passed instead of the
    support functions at every step). Also returns the codes each hop's descent visits
    (``visited[code, col, code']``). Openings with coinciding breakpoints are ``_UNSURE``.
    ``t``: :func:`_walk_tables` of ``phi`` if already computed (they serve both palms)."""
    m2, k = 2 * b.m, phi.size
    if t is None:
        t = _walk_tables(b, phi)
    terms = _stay_terms(phi[None, :], t["dl_l"], t["dr_l"], t["dl_r"], t["dr_r"], b.size)
    d = terms.d
    shape = (m2, k)
    # the region intervals do not depend on the tilt direction: kept with the tables
    key = "stay_forbid" if forbid else "stay"
    if key not in t:
        if forbid:
            free_minus, free_plus = t["ta_m"], t["ta_p"]
        else:
            free_minus = free_plus = np.zeros((m2, k), dtype=bool)
        flat_terms = type(terms)(*(np.broadcast_to(x, shape).ravel() for x in terms))
        t[key] = tuple(a.reshape(shape) for a in _stay_from(flat_terms, free_minus.ravel(),
                                                             free_plus.ravel()))
    valid, lo, hi = t[key]
    stays, nb, last = _exit_step(valid, lo, hi, np.broadcast_to(d, shape), s)
    nxt = np.full(shape, _TERMINAL)
    nxt[~valid] = _UNSURE
    crossed = np.zeros(shape, dtype=bool)
    visited = np.zeros((m2, k, m2), dtype=bool)
    visited[np.arange(m2), :, np.arange(m2)] = True  # the node's own region conditions
    rows, cols = np.nonzero(valid & ~stays)
    if rows.size:
        new, cr = _walk(b, t, rows, cols, phi[cols], nb[rows, cols], forbid, visited)
        nxt[rows, cols] = new
        crossed[rows, cols] = cr
    return nxt, crossed, nb, last, valid, lo, hi, visited, t["degenerate"]


def _relabel(b: _Batch, codes: np.ndarray, phi: np.ndarray, s: float) -> np.ndarray:
    """The node reported at the end of the tilt for a part resting on ``codes`` (the horizontal
    palm wins a four-point contact), as at the end of ``tilt._model_tilt``."""
    ce = _Cones(phi, s * 0.5 * (math.pi - phi))
    fin = _resting(b, ce, _bp(b, ce, codes), codes < b.m)
    return np.where((fin >= 0) & (fin % b.m != codes % b.m), fin, codes)


class _HopTable:
    """Hops of every node code at a set of openings (columns)."""

    def __init__(self, b: _Batch, phi: np.ndarray, s: float, forbid: bool,
                 tables: dict[str, np.ndarray] | None = None) -> None:
        n2 = 2 * b.m
        k = phi.size
        (self.next, self.crossed, self.entry, self.last, self.valid, self.lo, self.hi,
         self.visited, degenerate) = _table_hops(b, phi, s, forbid, tables)
        # the node reported at the end of the tilt is the node itself unless breakpoints
        # coincide (a four-point contact: the horizontal palm wins), as in _relabel
        self.final = np.repeat(np.arange(n2)[:, None], k, axis=1)
        dcols = np.flatnonzero(degenerate)
        if dcols.size:
            codes = np.repeat(np.arange(n2), dcols.size)
            self.final[:, dcols] = _relabel(b, codes, np.tile(phi[dcols], n2), s).reshape(
                n2, dcols.size)
        self.phi = phi
        self._cols: dict[int, tuple[list, list, list, list]] = {}

    def columns(self, col: int) -> tuple[list, list, list, list]:
        """Column ``col`` as lists: (next, crossed, last, final) per code."""
        hit = self._cols.get(col)
        if hit is None:
            hit = self._cols[col] = (self.next[:, col].tolist(), self.crossed[:, col].tolist(),
                                     self.last[:, col].tolist(), self.final[:, col].tolist())
        return hit

    def jobs(self, pairs: list[tuple[int, int]], xs: list[float]
             ) -> list[tuple[int, int, float, float, tuple, tuple]]:
        """The jobs ``(code, col, xs[col], xs[col + 1], hop at col, hop at col + 1)`` of the
        ``(code, col)`` pairs, each hop ``(next, crossed, last)`` at both ends of the cell."""
        if not pairs:
            return []
        n, i = np.array(pairs, dtype=np.intp).T
        ends = [list(zip(self.next[n, c].tolist(), self.crossed[n, c].tolist(),
                         self.last[n, c].tolist(), strict=True)) for c in (i, i + 1)]
        return [(a, k, xs[k], xs[k + 1], h0, h1)
                for (a, k), h0, h1 in zip(pairs, ends[0], ends[1], strict=True)]


def _compose(b: _Batch, table: _HopTable, starts: np.ndarray, s: float
             ) -> tuple[np.ndarray, np.ndarray, np.ndarray, list[np.ndarray]]:
    """Follow the hops from each start code at each column of ``table``: (final code, crossed,
    unsure, visited codes per event)."""
    n_s, k = starts.size, table.next.shape[1]
    cols = np.tile(np.arange(k), n_s)
    node = np.repeat(starts, k)
    d = 0.5 * (math.pi - table.phi)
    beta = (-s * d)[cols]
    final = np.full(node.size, _NONE)
    crossed = np.zeros(node.size, dtype=bool)
    unsure = np.zeros(node.size, dtype=bool)
    hist = [node.copy()]
    act = np.arange(node.size)
    for _ in range(8 * b.m + 8):
        if act.size == 0:
            break
        n, c, bb = node[act], cols[act], beta[act]
        inside = (table.valid[n, c] & (table.lo[n, c] - BETA_TOL <= bb)
                  & (bb <= table.hi[n, c] + BETA_TOL))
        nx = table.next[n, c]
        bad = ~inside | (nx == _UNSURE)
        unsure[act[bad]] = True
        term = ~bad & (nx == _TERMINAL)
        final[act[term]] = table.final[n[term], c[term]]
        none = ~bad & (nx == _NONE)
        move = ~bad & ~term & ~none
        mi = act[move]
        crossed[mi] |= table.crossed[n[move], c[move]]
        node[mi] = nx[move]
        beta[mi] = table.entry[n[move], c[move]]
        lastm = table.last[n[move], c[move]]
        final[mi[lastm]] = table.final[nx[move][lastm], c[move][lastm]]
        act = mi[~lastm]
        step = np.full(node.size, -1)
        step[mi] = node[mi]
        hist.append(step)
    unsure[act] = True
    return (final.reshape(n_s, k), crossed.reshape(n_s, k), unsure.reshape(n_s, k),
            [h.reshape(n_s, k) for h in hist])


def _key_of(b: _Batch, start: int, final: int, crossed: bool) -> tuple:
    if final < 0:
        return (None, None, "balanced")
    q = "left" if final < b.m else "right"
    p = "left" if start < b.m else "right"
    return (final % b.m, q, "blocked" if q == p else
            ("sliding-transfer" if crossed else "transfer"))


def _keys_of(b: _Batch, starts: np.ndarray, final: np.ndarray, crossed: np.ndarray
             ) -> list[list[tuple]]:
    """:func:`_key_of` of every (start row, column) of ``final`` and ``crossed``."""
    start_left = (starts < b.m)[:, None]
    land_left = final < b.m
    kind = np.where(land_left == start_left, 2, np.where(crossed, 1, 0))
    names = ("transfer", "sliding-transfer", "blocked")
    out = []
    for f_row, k_row in zip(final.tolist(), kind.tolist(), strict=True):
        out.append([(None, None, "balanced") if f < 0 else
                    (f % b.m, "left" if f < b.m else "right", names[kk])
                    for f, kk in zip(f_row, k_row, strict=True)])
    return out


#: Cells of the grid of openings per palm at whose centres (and both ends of the range) the hops
#: of every node are tabulated (one batch for all nodes). The partitions do not depend on it
#: (``examples/grid_check.py``); 96 cells cost less work than 64, 128 or 192 on the benchmark's
#: 20-gons and round 40-gons (a coarser grid has more changes per cell, a finer one more cells;
#: ``examples/partition_phases.py --grid``).
HOP_GRID = 96


def _hop_keys(b: _Batch, codes: np.ndarray, xs: np.ndarray, s: Any, forbid: bool
              ) -> list[tuple[int, bool, bool]]:
    nxt, cr, _, last, _, _, _ = _hops(b, codes, _clamp(xs), s, forbid)
    return list(zip(nxt.tolist(), cr.tolist(), last.tolist(), strict=True))


def _multisect_hops(b: _Batch, jobs: list[tuple[int, int, float, float, tuple, tuple]], s: Any,
                    forbid: bool, keys: list) -> dict[Any, list[tuple[float, tuple]]]:
    """Multisection of the hop of node ``code`` on the cell ``[a, z]`` (column ``col``) for each
    job ``(code, col, a, z, hop at a, hop at z)``: the sorted changes ``[(opening, hop right of
    it)]`` gathered per ``keys[job]``; every job's brackets multisected in one batch per round,
    each with its own tilt direction ``s`` (one for all jobs or one per job)."""
    s_job = np.broadcast_to(np.asarray(s, dtype=float), (len(jobs),))
    codes = np.array([j[0] for j in jobs], dtype=np.intp)

    def evaluate(owners: np.ndarray, pts: np.ndarray) -> list:
        return _hop_keys(b, codes[owners], pts, s_job[owners], forbid)

    out: dict[Any, list[tuple[float, tuple]]] = {k: [] for k in keys}
    # a job with the same hop at both ends is multisected too (its first round's points show a
    # change inside, if any)
    brackets = [(n, j[2], j[3], j[4], j[5]) for n, j in enumerate(jobs)]
    for n, x, _, right in _multisection(brackets, evaluate, _HOP_POINTS, FLICKER_WIDTH,
                                        _ROOT_BUDGET):
        out[keys[n]].append((x, right))
    for v in out.values():
        v.sort()
    return out


# ------------------------------------------------ locating a hop's change by its root
#: Kinds of the continuous conditions a hop decides with (:func:`_conditions`); a hop changes
#: only where one of them changes sign (or at a four-point contact, where the breakpoints'
#: order and support vertices change).
_STAY, _LAST, _GAP, _VALID_A, _VALID_B, _DOWN_PLUS, _DOWN_MINUS = range(7)


def _sinusoid_max(p: np.ndarray, q: np.ndarray, d: np.ndarray, cd: np.ndarray, sd: np.ndarray
                  ) -> np.ndarray:
    """max of ``p cos x + q sin x`` over ``[-d, d]`` (d <= pi / 2; ``cd, sd = cos d, sin d``)."""
    x0 = np.arctan2(q, p)
    inside = np.abs(x0) <= d
    ends = np.maximum(p * cd - q * sd, p * cd + q * sd)
    return np.where(inside, np.hypot(p, q), ends)


#: Step (rad) of the one-sided differences that tell whether a condition's magnitude falls
#: inward from the ends of a cell or segment: far above the conditions' round-off (~1e-15 of
#: their O(1) size), far below a cell (~0.025 rad).
_DIP_STEP = 1e-6


def _inner(lo: np.ndarray, hi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The points :data:`_DIP_STEP` inside the ends of the intervals ``[lo, hi]`` of (clamped)
    openings, at most the other end: taken after clamping, so that an interval that ends at a
    limit of the model (phi = pi, its outcome read at pi - FLAT_PHI_MARGIN) still has its
    one-sided differences there."""
    return np.minimum(lo + _DIP_STEP, hi), np.maximum(hi - _DIP_STEP, lo)


#: A condition with the same sign at both ends of a cell or segment can still change sign twice
#: inside (a near-tangency: an equilibrium that appears and vanishes again within the cell). When
#: its magnitude falls inward from both ends, the cubic Hermite interpolant of the ends' values
#: and one-sided slopes predicts its smallest magnitude inside; below this fraction of the
#: smaller end magnitude the interval is examined for the two sign changes.
_DIP_FRACTION = 0.5

#: Points of the Hermite interpolant at which its smallest magnitude is read.
_HERMITE_T = np.linspace(0.0, 1.0, 33)[1:-1]

#: Points :func:`_dips` proposes per interval: the Hermite interpolant's smallest point and
#: the zeros of the two ends' tangents.
_DIP_CANDIDATES = 3


def _dips(fa: np.ndarray, fa_in: np.ndarray, fb: np.ndarray, fb_in: np.ndarray,
          width: np.ndarray, step_a: np.ndarray, step_b: np.ndarray
          ) -> tuple[np.ndarray, np.ndarray]:
    r"""Whether a condition with values ``fa``, ``fb`` at the ends of an interval of ``width``
    (``fa_in``, ``fb_in`` at ``step_a``, ``step_b`` inside them) may change sign twice inside,
    and where to look: ``(flag, t)``, ``t[..., :]`` up to :data:`_DIP_CANDIDATES` points in
    units of the interval (NaN where unused).

    With the same sign at both ends, the magnitude :math:`g = \pm f` is examined two ways:

    * the tangent at an end where g falls inward reaches zero inside the interval (a steep end:
      looked at where the tangent reaches zero);
    * g falls inward from both ends and the cubic Hermite interpolant of the ends' values and
      one-sided slopes dips below :data:`_DIP_FRACTION` of :math:`\min(g_a, g_b)` (looked at
      the interpolant's smallest point).

    Either flags the interval (elementwise; the arrays broadcast); :func:`_at_dip` reads the
    condition at the points."""
    fa, fa_in, fb, fb_in, width, step_a, step_b = np.broadcast_arrays(
        fa, fa_in, fb, fb_in, width, step_a, step_b)
    pos = fa >= 0.0
    sg = np.where(pos, 1.0, -1.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        ma = sg * (fa_in - fa) / step_a
        mb = sg * (fb - fb_in) / step_b
    same = (pos == (fb >= 0.0)) & (step_a > 0.0) & (step_b > 0.0)
    ga, gb = sg * fa, sg * fb
    t = np.full((*fa.shape, _DIP_CANDIDATES), np.nan)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        t_a = np.where(same & (ma < 0.0), ga / (-ma * width), np.inf)
        t_b = np.where(same & (mb > 0.0), 1.0 - gb / (mb * width), -np.inf)
    lo_t, hi_t = _HERMITE_T[0], _HERMITE_T[-1]
    steep_a, steep_b = t_a < 1.0, t_b > 0.0
    t[..., 1] = np.where(steep_a, np.clip(t_a, lo_t, hi_t), np.nan)
    t[..., 2] = np.where(steep_b, np.clip(t_b, lo_t, hi_t), np.nan)
    out = same & (ma < 0.0) & (mb > 0.0)
    idx = np.nonzero(out)
    if idx[0].size:
        h = _HERMITE_T[None, :]
        ha, hb = ga[idx][:, None], gb[idx][:, None]
        w = width[idx][:, None]
        herm = (ha * (2 * h**3 - 3 * h**2 + 1) + w * ma[idx][:, None] * (h**3 - 2 * h**2 + h)
                + hb * (-2 * h**3 + 3 * h**2) + w * mb[idx][:, None] * (h**3 - h**2))
        dip = herm.min(axis=1) < _DIP_FRACTION * np.minimum(ha, hb)[:, 0]
        out[idx] = dip
        t[(*idx, np.full(idx[0].size, 0))] = np.where(dip, _HERMITE_T[herm.argmin(axis=1)],
                                                      np.nan)
    return out | steep_a | steep_b, t


def _at_dip(b: _Batch, nodes: np.ndarray, codes: np.ndarray, kinds: np.ndarray, lo: np.ndarray,
            hi: np.ndarray, t: np.ndarray, fa: np.ndarray, fb: np.ndarray, s: Any, forbid: bool
            ) -> tuple[np.ndarray, ...]:
    """The conditions (``kinds`` at breakpoint ``codes`` of node ``nodes``' hop) flagged by
    :func:`_dips` on ``[lo, hi]``, read at its points ``t`` (rows; NaN unused) and the
    smallest magnitude kept: ``(crosses, near, f, x)``: the value ``f`` there (at ``x``) has
    the other sign than at the ends ``fa``, ``fb`` (two sign changes, one on each side of
    ``x``), or its magnitude is below :data:`_DIP_FRACTION` of the ends' (the prediction was not
    accurate enough to tell: the interval is sampled)."""
    rows, cols = np.nonzero(np.isfinite(t))
    x_all = lo[rows] + t[rows, cols] * (hi[rows] - lo[rows])
    s_all = np.broadcast_to(np.asarray(s, dtype=float), lo.shape)[rows]
    f_all = _conditions(b, nodes[rows], codes[rows], kinds[rows], _clamp(x_all), s_all, forbid)
    sg = np.where(fa >= 0.0, 1.0, -1.0)
    mag = np.full(t.shape, np.inf)
    mag[rows, cols] = sg[rows] * f_all
    best = mag.argmin(axis=1)
    pick = np.arange(lo.size)
    g = mag[pick, best]
    f = sg * g
    x = lo + t[pick, best] * (hi - lo)
    crosses = g < 0.0
    near = ~crosses & (g < _DIP_FRACTION * np.minimum(sg * fa, sg * fb))
    return crosses, near, f, x


def _region_terms(b: _Batch, n: np.ndarray, phi: np.ndarray, forbid: bool,
                  data: tuple[np.ndarray, ...] | None = None,
                  base: tuple[np.ndarray, ...] | None = None) -> tuple[np.ndarray, ...]:
    """The parts of :func:`_hop_state` that do not depend on the tilt direction: ``(d, lo,
    hi_raw, gap, valid_a, valid_b, k)``: the half-opening, the region interval's ends, the
    conditions ``_GAP``, ``_VALID_A``, ``_VALID_B``, and the energy weights' denominator.
    ``data``: the support derivatives and free sides if known; ``base``: their
    :func:`_region_base` if known (it serves both device modes)."""
    if data is None:
        th, dl_l, dr_l, dl_r, dr_r, bl_l, ab_l, bl_r, ab_r = _bp_data(b, n, phi)
        free_minus, free_plus = _free_sides(b, phi, th, (bl_l, bl_r), (ab_l, ab_r), forbid)
    else:
        dl_l, dr_l, dl_r, dr_r, free_minus, free_plus = data
    if base is None:
        base = _region_base(b, phi, dl_l, dr_l, dl_r, dr_r)
    d, a0, a1, b0, b1, smax_a, smax_b, k = base
    a0, a1 = np.where(free_minus, -d, a0), np.where(free_minus, d, a1)
    b0, b1 = np.where(free_plus, -d, b0), np.where(free_plus, d, b1)
    lo, hi_raw = np.maximum(a0, b0), np.minimum(a1, b1)
    gap = hi_raw - lo + BETA_TOL
    valid_a = np.where(free_minus, 1.0, smax_a)
    valid_b = np.where(free_plus, 1.0, smax_b)
    return d, lo, hi_raw, gap, valid_a, valid_b, k


def _region_base(b: _Batch, phi: np.ndarray, dl_l: np.ndarray, dr_l: np.ndarray,
                 dl_r: np.ndarray, dr_r: np.ndarray) -> tuple[np.ndarray, ...]:
    """What :func:`_region_terms` computes before the free sides (the device mode) enter:
    ``(d, a0, a1, b0, b1, smax_a, smax_b, k)``: the half-opening, the ends of the intervals where
    each one-sided slope condition holds, each sinusoid's largest value plus its tolerance, and
    the energy weights' denominator."""
    t = _stay_terms(phi, dl_l, dr_l, dl_r, dr_r, b.size)
    d, tol, cd, sd = t.d, t.tol, t.cd, t.sd
    _, a0, a1, _, b0, b1 = _nonneg_pair(t.pa, t.qa, t.pb, t.qb, d, tol, cd, sd)
    smax_a = _sinusoid_max(t.pa, t.qa, d, cd, sd) + tol
    smax_b = _sinusoid_max(t.pb, t.qb, d, cd, sd) + tol
    return d, a0, a1, b0, b1, smax_a, smax_b, t.k


def _hop_state(b: _Batch, n: np.ndarray, phi: np.ndarray, s: Any, forbid: bool,
               data: tuple[np.ndarray, ...] | None = None,
               terms: tuple[np.ndarray, ...] | None = None) -> tuple[np.ndarray, ...]:
    r"""The region conditions of the hop of node ``n`` at opening ``phi`` and its re-settling
    tilt: ``(values, nb, c_l, c_r)``, ``values[:, kind]`` for the kinds ``_STAY`` ..
    ``_VALID_B`` below ``_DOWN_PLUS`` (each decision of :func:`_hops` is the sign of one):

    * ``_STAY``: :math:`(\beta_{exit} - \beta_{end}) s` (>= 0: the part stays to the end);
    * ``_LAST``: the same plus the re-settling push (>= 0: the hop re-settles at the end);
    * ``_GAP``, ``_VALID_A``, ``_VALID_B``: the region interval is not empty (>= 0 each).

    ``nb`` is the tilt the hop re-settles at, ``c_l``, ``c_r`` the energy weights there.
    ``data``: the node's support derivatives and free sides ``(dl_l, dr_l, dl_r, dr_r,
    free_minus, free_plus)`` if known (the walk tables' at grid openings); ``terms``: its
    :func:`_region_terms` if known (they serve both tilt directions).
    """
    from .tilt import EVENT_STEP

    if terms is None:
        terms = _region_terms(b, n, phi, forbid, data)
    d, lo, hi_raw, gap, valid_a, valid_b, k = terms
    size = phi.size
    exit_b = np.where(np.asarray(s) > 0, np.maximum(lo, hi_raw), lo)  # s: scalar or per element
    b_end = s * d
    stay = (exit_b - b_end) * s
    nb = np.where(stay + EVENT_STEP >= 0.0, b_end, exit_b + s * EVENT_STEP)
    values = np.empty((size, _DOWN_PLUS))
    values[:, _STAY] = stay
    values[:, _LAST] = stay + EVENT_STEP
    values[:, _GAP] = gap
    values[:, _VALID_A] = valid_a
    values[:, _VALID_B] = valid_b
    return (values, nb, *_weights(d, k, nb))


def _slope_values(b: _Batch, c_l: np.ndarray, c_r: np.ndarray, dl_l: np.ndarray,
                  dr_l: np.ndarray, dl_r: np.ndarray, dr_r: np.ndarray
                  ) -> tuple[np.ndarray, np.ndarray]:
    r"""``_DOWN_PLUS`` and ``_DOWN_MINUS`` at a breakpoint c from the energy weights and the
    one-sided support derivatives there (left ``dl``, right ``dr``, on the left and right palm):
    :math:`U'(\theta_c^+) + tol = c_L d^+_L + c_R d^+_R + tol` (< 0: the descent goes on past
    c) and :math:`U'(\theta_c^-) - tol = c_L d^-_L + c_R d^-_R - tol` (> 0: it goes back)."""
    return c_l * dr_l + c_r * dr_r + b.tol, c_l * dl_l + c_r * dl_r - b.tol


def _walk_slopes(b: _Batch, c_l: np.ndarray, c_r: np.ndarray, walk: dict[str, Any],
                 cc: np.ndarray, col: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """:func:`_slope_values` at breakpoints ``cc`` with the support derivatives of the walk
    tables ``walk`` at columns ``col``."""
    return _slope_values(b, c_l, c_r, *(walk[name][cc, col]
                                        for name in ("dl_l", "dr_l", "dl_r", "dr_r")))


def _conditions(b: _Batch, n: np.ndarray, c: np.ndarray, kind: np.ndarray, phi: np.ndarray,
                s: Any, forbid: bool) -> np.ndarray:
    """Condition ``kind`` (:func:`_hop_state`, :func:`_slope_values` at breakpoint ``c``) of
    the hop of node ``n`` at opening ``phi``, elementwise (tilt direction ``s``: one for all, or
    one per element)."""
    region = kind < _DOWN_PLUS
    i = np.flatnonzero(~region)
    size = phi.size
    # the breakpoint data of the nodes and of the slope conditions' breakpoints in one call
    th, dl_l, dr_l, dl_r, dr_r, bl_l, ab_l, bl_r, ab_r = _bp_data(
        b, np.concatenate([n, c[i]]), np.concatenate([phi, phi[i]]))
    free_minus, free_plus = _free_sides(b, phi, th[:size], (bl_l[:size], bl_r[:size]),
                                        (ab_l[:size], ab_r[:size]), forbid)
    values, _, c_l, c_r = _hop_state(b, n, phi, s, forbid, (
        dl_l[:size], dr_l[:size], dl_r[:size], dr_r[:size], free_minus, free_plus))
    out = np.empty(size)
    out[region] = values[np.flatnonzero(region), kind[region]]
    if i.size:
        plus, minus = _slope_values(b, c_l[i], c_r[i], dl_l[size:], dr_l[size:], dl_r[size:],
                                    dr_r[size:])
        out[i] = np.where(kind[i] == _DOWN_PLUS, plus, minus)
    return out


#: Iterations of the bracketing root finder (:func:`_roots`): smooth conditions converge in
#: well under ten; where the steps fall back to bisection, 20 iterations leave a bracket of
#: about 1e-6 rad of the cell, below MIN_INTERVAL_WIDTH: it becomes a sliver between two cuts,
#: which the runs give to their neighbours.
_ROOT_ITERATIONS = 20

#: Chandrupatla steps before the brackets still open are located by multisection of their
#: condition (:data:`_ROOT_POINTS` points per round, each round shrinks a bracket 17-fold):
#: smooth conditions converge within these steps (on six seeded 20-gons of the benchmark about
#: a quarter of the brackets are still open after six steps, one in six after eight, most of
#: them at a jump of their condition); a jump would take ~25 bisections.
_ROOT_FAST = 8
_ROOT_POINTS = 16

#: Points per multisection round of :func:`_roots` shared by the brackets still open (at least
#: _ROOT_POINTS each): a round's cost is mostly fixed (a few hundred numpy calls), so a few
#: brackets get more points and fewer rounds.
_ROOT_BUDGET = 512


def _roots(fun: Any, lo: np.ndarray, hi: np.ndarray, flo: np.ndarray, fhi: np.ndarray
           ) -> tuple[np.ndarray, np.ndarray]:
    """Vectorized bracketing root finder (Chandrupatla's method: inverse quadratic steps where
    they are safe, bisection elsewhere): a sign change of ``fun(x, idx)`` in each
    ``[lo, hi]`` (``flo``, ``fhi`` of opposite signs), to LOCATE_TOL where it converges within
    _ROOT_ITERATIONS. Returns the final brackets ``(lo, hi)``."""
    x1, x2, f1, f2 = hi.copy(), lo.copy(), fhi.copy(), flo.copy()
    x3, f3 = x2.copy(), f2.copy()
    t = np.full(lo.size, 0.5)
    act = np.arange(lo.size)
    for it in range(_ROOT_ITERATIONS):
        if act.size == 0:
            break
        xt = x1[act] + t[act] * (x2[act] - x1[act])
        ft = fun(xt, act)
        same = (ft >= 0.0) == (f1[act] >= 0.0)
        i_s, i_o = act[same], act[~same]
        x3[i_s], f3[i_s] = x1[i_s], f1[i_s]
        x3[i_o], f3[i_o] = x2[i_o], f2[i_o]
        x2[i_o], f2[i_o] = x1[i_o], f1[i_o]
        x1[act], f1[act] = xt, ft
        a1, a2, a3 = x1[act], x2[act], x3[act]
        g1, g2, g3 = f1[act], f2[act], f3[act]
        span = np.abs(a2 - a1)
        tl = np.where(span > 0.0, 0.5 * LOCATE_TOL / np.maximum(span, 1e-300), 1.0)
        done = (tl > 0.5) | (g1 == 0.0) | (g2 == 0.0)
        with np.errstate(divide="ignore", invalid="ignore"):
            xi = (a1 - a2) / (a3 - a2)
            ph = (g1 - g2) / (g3 - g2)
            quad = (1.0 - np.sqrt(np.clip(1.0 - xi, 0.0, None)) < ph) & (ph < np.sqrt(
                np.clip(xi, 0.0, None)))
            tq = (g1 / (g2 - g1) * g3 / (g2 - g3)
                  + (a3 - a1) / (a2 - a1) * g1 / (g3 - g1) * g2 / (g3 - g2))
        tn = np.where(quad & np.isfinite(tq), tq, 0.5)
        t[act] = np.clip(tn, np.minimum(tl, 0.5), np.maximum(1.0 - tl, 0.5))
        act = act[~done]
        if it + 1 >= _ROOT_FAST and act.size:
            break
    lo_out, hi_out = np.minimum(x1, x2), np.maximum(x1, x2)
    for x, f in ((x1, f1), (x2, f2)):  # an exact zero is the root
        z = f == 0.0
        lo_out[z] = hi_out[z] = x[z]
    act = act[lo_out[act] < hi_out[act]]
    if act.size:
        # brackets still wide after the fast steps (a kink or a steep condition): multisection
        # on the condition, _ROOT_POINTS per bracket and round
        q = max(_ROOT_POINTS, _ROOT_BUDGET // act.size)
        frac = np.arange(1, q + 1) / (q + 1)
        lo_a, hi_a = lo_out[act], hi_out[act]
        f_lo = np.where(x1[act] < x2[act], f1[act], f2[act])
        for _ in range(_ROOT_ITERATIONS):
            wide = hi_a - lo_a > LOCATE_TOL
            if not wide.any():
                break
            w = np.flatnonzero(wide)
            pts = lo_a[w, None] + frac[None, :] * (hi_a[w] - lo_a[w])[:, None]
            fv = fun(pts.ravel(), np.repeat(act[w], q)).reshape(w.size, q)
            same = (fv >= 0.0) == (f_lo[w] >= 0.0)[:, None]
            first = np.argmin(same, axis=1)  # the first point past a sign change
            k = np.where(same.all(axis=1), q, first)
            new_lo = np.where(k > 0, pts[np.arange(w.size), np.maximum(k - 1, 0)], lo_a[w])
            new_hi = np.where(k < q, pts[np.arange(w.size), np.minimum(k, q - 1)], hi_a[w])
            f_lo[w] = np.where(k > 0, fv[np.arange(w.size), np.maximum(k - 1, 0)], f_lo[w])
            lo_a[w], hi_a[w] = new_lo, new_hi
        lo_out[act], hi_out[act] = lo_a, hi_a
    return lo_out, hi_out


def _four_point_contacts(b: _Batch) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """:func:`quasistatic.palms.partition.four_point_contacts` of the part with the node codes
    of the two breakpoints (edge i on the left palm, edge j on the right), kept per part."""
    hit = b.cache.get("four-point")
    if hit is None:
        phi, i, j = four_point_contacts(b.alpha)
        hit = b.cache["four-point"] = (phi, i, j + b.m)
    return hit


def _grid_region(b: _Batch, walk: dict[str, Any], ph: np.ndarray, s: float,
                 forbid: bool) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Every node's region conditions ``(m2, k, _DOWN_PLUS)`` and its hop's energy weights
    ``c_l``, ``c_r`` ``(m2, k)`` at the (clamped) openings ``ph`` of the walk tables ``walk``
    (the direction-free :func:`_region_terms` are kept in ``walk``)."""
    m2, k = 2 * b.m, ph.size
    codes = np.repeat(np.arange(m2), k)
    phis = np.tile(ph, m2)
    # the terms that do not depend on the tilt direction, kept with the tables for both palms
    key = "region_terms_forbid" if forbid else "region_terms"
    terms = walk.get(key)
    if terms is None:
        none = np.zeros(m2 * k, dtype=bool)
        slopes = tuple(walk[name].ravel() for name in ("dl_l", "dr_l", "dl_r", "dr_r"))
        base = walk.get("region_base")  # the same in both device modes
        if base is None:
            base = walk["region_base"] = _region_base(b, phis, *slopes)
        data = (*slopes, walk["ta_m"].ravel() if forbid else none,
                walk["ta_p"].ravel() if forbid else none)
        terms = walk[key] = _region_terms(b, codes, phis, forbid, data, base)
    region, _, c_l, c_r = _hop_state(b, codes, phis, s, forbid, terms=terms)
    return region.reshape(m2, k, -1), c_l.reshape(m2, k), c_r.reshape(m2, k)


def _moving(b: _Batch, table: _HopTable, walk: dict[str, np.ndarray], xs: np.ndarray,
            s: float, forbid: bool, inner: tuple[dict, dict] | None = None
            ) -> tuple[np.ndarray, np.ndarray]:
    """``(moving, dipping)``; ``moving[n, i]``: the hop of node n may change inside the cell
    ``(xs[i], xs[i + 1])``:
    it differs at the cell's ends, or one of its conditions (:func:`_hop_state` and
    :func:`_slope_values` at the breakpoints its descent visits at either end) changes
    sign across the cell or may change sign twice inside it (:func:`_dips`, from the walk
    tables ``inner`` at :data:`_DIP_STEP` inside each cell's ends, confirmed at the dip by
    :func:`_at_dip`; ``dipping[n, i]`` marks those), or a four-point contact inside the cell
    involves one of those breakpoints."""
    k = xs.size
    ph = _clamp(xs)
    region, c_l, c_r = _grid_region(b, walk, ph, s, forbid)
    dipping = np.zeros((2 * b.m, k - 1), dtype=bool)
    vis = table.visited
    near = vis[:, :-1] | vis[:, 1:]
    out = table.next[:, :-1] != table.next[:, 1:]
    out |= table.crossed[:, :-1] != table.crossed[:, 1:]
    out |= table.last[:, :-1] != table.last[:, 1:]
    out |= ((region[:, :-1] >= 0.0) != (region[:, 1:] >= 0.0)).any(axis=2)
    nn, ii, cc = np.nonzero(near)  # (node, cell, breakpoint) of the slope conditions
    jj = ii + 1
    # (_DOWN_PLUS, _DOWN_MINUS) at the cells' lower and upper ends
    ends_a = _walk_slopes(b, c_l[nn, ii], c_r[nn, ii], walk, cc, ii)
    ends_b = _walk_slopes(b, c_l[nn, jj], c_r[nn, jj], walk, cc, jj)
    slopes = list(zip(ends_a, ends_b, strict=True))
    for fa, fb in slopes:
        flip = (fa >= 0.0) != (fb >= 0.0)
        out[nn[flip], ii[flip]] = True
    if inner is not None:
        ph_a, ph_b = _inner(ph[:-1], ph[1:])
        reg_a, cl_a, cr_a = _grid_region(b, inner[0], ph_a, s, forbid)
        reg_b, cl_b, cr_b = _grid_region(b, inner[1], ph_b, s, forbid)
        width = ph[1:] - ph[:-1]
        step_a, step_b = ph_a - ph[:-1], ph[1:] - ph_b
        flag, t_pts = _dips(region[:, :-1], reg_a, region[:, 1:], reg_b, width[None, :, None],
                            step_a[None, :, None], step_b[None, :, None])
        rn, ri, rk = np.nonzero(flag)
        cand = [(rn, ri, np.zeros(rn.size, dtype=np.intp), rk, t_pts[rn, ri, rk],
                 region[rn, ri, rk], region[rn, ri + 1, rk])]
        wa, wb = inner
        in_a = _walk_slopes(b, cl_a[nn, ii], cr_a[nn, ii], wa, cc, ii)
        in_b = _walk_slopes(b, cl_b[nn, ii], cr_b[nn, ii], wb, cc, ii)
        for (fa, fb), fa_in, fb_in, kind in zip(slopes, in_a, in_b, (_DOWN_PLUS, _DOWN_MINUS),
                                                strict=True):
            flag, t_pts = _dips(fa, fa_in, fb, fb_in, width[ii], step_a[ii], step_b[ii])
            q = np.flatnonzero(flag)
            cand.append((nn[q], ii[q], cc[q], np.full(q.size, kind), t_pts[q], fa[q], fb[q]))
        n_d, i_d, c_d, k_d, t_d, fa_d, fb_d = (np.concatenate(col) for col in zip(*cand,
                                                                                   strict=True))
        if n_d.size:
            crosses, near_zero, _, _ = _at_dip(b, n_d, c_d, k_d, xs[i_d], xs[i_d + 1], t_d,
                                               fa_d, fb_d, s, forbid)
            keep = crosses | near_zero
            out[n_d[keep], i_d[keep]] = True
            dipping[n_d[keep], i_d[keep]] = True
    cf, c1, c2 = _four_point_contacts(b)
    cell = np.searchsorted(xs, cf) - 1
    ok = (cell >= 0) & (cell < k - 1)
    i, a, z = cell[ok], c1[ok], c2[ok]
    # per contact, the nodes whose chain visits one of its breakpoints; OR-ed into its cell
    # (several contacts may share a cell)
    np.logical_or.at(out.T, i, (near[:, i, a] | near[:, i, z]).T)
    return out, dipping


#: 0 for the left palm's breakpoints, 1 for the right's (their codes start at m).
_PALM_FIRST = np.array([0, 1])


def _point_hop_keys(b: _Batch, codes: np.ndarray, xs: np.ndarray, s: Any, forbid: bool,
                    visited: np.ndarray | None = None) -> list[tuple[int, bool, bool]]:
    """:func:`_hop_keys` of node ``codes[i]`` at opening ``xs[i]`` (the same decisions as
    :func:`_hops`): the region interval from the node's breakpoint data, then the descent of U
    with the support data of each breakpoint it reaches computed there (:func:`_bp_data`) and
    the next breakpoint found among the 2m closed-form ones. Marks ``visited[i, code]`` for
    the node and every breakpoint the descent stands on, if given."""

    ph = _clamp(xs)
    n = ph.size
    if visited is not None:
        visited[np.arange(n), codes] = True
    th, dl_l, dr_l, dl_r, dr_r, kl_l, kr_l, kl_r, kr_r = _bp_data(b, codes, ph)
    off_l, psi_r0 = 0.5 * (math.pi + ph) + math.pi, 0.5 * (math.pi - ph)
    alpha = b.alpha
    cols = np.arange(n)

    def bp_at(code: np.ndarray, cl: np.ndarray) -> np.ndarray:
        """The breakpoint of ``code`` at the openings of the points ``cl`` (as in
        :func:`_walk_tables`: a left code's edge flat on the left palm, a right code's on the
        right)."""
        left = code < b.m
        return _wrap(np.where(left, off_l[cl], psi_r0[cl]) - alpha[np.where(left, code,
                                                                             code - b.m)])

    def nearest(theta: np.ndarray, cl: np.ndarray, plus: np.ndarray) -> tuple[np.ndarray, ...]:
        """The next breakpoint beyond ANGLE_TOL from ``theta`` in direction ``plus``: (code,
        its angle, distance). On each palm the breakpoints lie in the cyclic order of the
        edge directions, so the next one follows by bisection of the sorted directions; it
        and its two neighbours are compared by the exact distances (mod 2 pi, the lowest
        code wins a tie), which makes the result that of the minimum over all 2m codes."""
        sgn = np.where(plus, 1.0, -1.0)
        offs = np.stack([off_l[cl], psi_r0[cl]])  # (palm, point)
        e = _next_edges(b, offs, theta, sgn)
        codes_c = e + _PALM_FIRST[:, None, None] * b.m
        # theta and the breakpoints lie in (-pi, pi], so the difference lies in (-2 pi, 2 pi):
        # mod 2 pi is one addition there (the same values as np.mod)
        dist = sgn * (_wrap(offs[:, None, :] - alpha[e]) - theta)
        dist = np.where(dist < 0.0, dist + _TWO_PI, dist)
        dist = np.where(dist > ANGLE_TOL, dist, np.inf)
        dm = dist.min(axis=(0, 1))
        nx = np.where(dist == dm, codes_c, 2 * b.m).min(axis=(0, 1))
        return nx, theta + sgn * dm, dm

    def flat(edge: np.ndarray, theta: np.ndarray, cl: np.ndarray) -> np.ndarray:
        return ((np.abs(_wrap(theta - bp_at(edge, cl))) <= REST_TOL)
                | (np.abs(_wrap(theta - bp_at(edge + b.m, cl))) <= REST_TOL))

    def ahead(theta: np.ndarray, cl: np.ndarray, plus: np.ndarray, kl: np.ndarray,
              kr: np.ndarray) -> np.ndarray:
        _, nxt_th, _ = nearest(theta, cl, plus)
        return (kr == (kl + 1) % b.m) & flat(kl, theta, cl) & flat(kl, nxt_th, cl)

    if forbid:
        fm = ahead(th, cols, np.zeros(n, dtype=bool), kl_l, kl_r)
        fp = ahead(th, cols, np.ones(n, dtype=bool), kr_l, kr_r)
    else:
        fm = fp = np.zeros(n, dtype=bool)
    terms = _stay_terms(ph, dl_l, dr_l, dl_r, dr_r, b.size)
    valid, lo, hi = _stay_from(terms, fm, fp)
    d, kk = terms.d, terms.k
    stays, nb, last = _exit_step(valid, lo, hi, d, s)
    nxt = np.full(n, _TERMINAL)
    nxt[~valid] = _UNSURE
    crossed = np.zeros(n, dtype=bool)
    act = np.flatnonzero(valid & ~stays)
    c_l, c_r = _weights(d, kk, nb)
    cur = codes.copy()
    data = (dl_l, dr_l, dl_r, dr_r, kl_l, kr_l, kl_r, kr_r)
    here = [a[act] for a in data]
    theta = th[act]
    for _ in range(8 * b.m + 4):
        if act.size == 0:
            break
        e_dl_l, e_dr_l, e_dl_r, e_dr_r, e_kl_l, e_kr_l, e_kl_r, e_kr_r = here
        dl = c_l[act] * e_dl_l + c_r[act] * e_dl_r
        dr = c_l[act] * e_dr_l + c_r[act] * e_dr_r
        down_plus, down_minus = dr < -b.tol, dl > b.tol
        done = ~(down_plus | down_minus)
        plus = np.where(down_plus & down_minus, -dr >= dl, down_plus)
        kl = np.where(plus, e_kr_l, e_kl_l)
        kr = np.where(plus, e_kr_r, e_kl_r)
        # the next breakpoint of the points that go on (g)
        g = np.flatnonzero(~done)
        nx, nxt_th, dm = nearest(theta[g], act[g], plus[g])
        # a sliding transfer ahead: the two support vertices are the ends of one edge (it
        # bridges the hinge), flat at this breakpoint and at the next (tested where they are)
        ta = kr[g] == (kl[g] + 1) % b.m
        if ta.any():
            w = np.flatnonzero(ta)
            gw = g[w]
            ta[w] = flat(kl[gw], theta[gw], act[gw]) & flat(kl[gw], nxt_th[w], act[gw])
        if forbid:
            done[g[ta]] = True
            go = ~ta
        else:
            crossed[act[g[ta]]] = True
            go = np.ones(g.size, dtype=bool)
        fin = act[done]
        nxt[fin] = np.where(cur[fin] == codes[fin], _UNSURE, cur[fin])
        # a breakpoint within _COINCIDE_TOL ahead: the model merges them (left to it)
        close = go & (dm <= _COINCIDE_TOL)
        nxt[act[g[close]]] = _UNSURE
        go &= ~close
        act = act[g[go]]
        cur[act] = nx[go]
        if visited is not None:
            visited[act, cur[act]] = True
        theta = _wrap(nxt_th[go])
        res = _bp_data(b, cur[act], ph[act])
        here = list(res[1:])
    nxt[act] = _UNSURE
    return list(zip(nxt.tolist(), crossed.tolist(), last.tolist(), strict=True))


def _walk(b: _Batch, t: dict[str, np.ndarray], start: np.ndarray, cols: np.ndarray,
          phi: np.ndarray, nb: np.ndarray, forbid: bool,
          visited: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """The descent of U from the breakpoint of ``start`` at the cone ``(phi, nb)`` on the walk
    tables ``t`` (column ``cols``): (node code it stops at or ``_UNSURE``, sliding transfer
    crossed). Marks ``visited[start, col, code]`` if given."""
    dg, _, kk = _half_opening(phi)
    c_l, c_r = _weights(dg, kk, nb)
    cur = start.copy()
    cr = np.zeros(start.size, dtype=bool)
    stop = np.full(start.size, -1)
    act = np.arange(start.size)
    tl = b.tol
    for _ in range(8 * b.m + 4):
        if act.size == 0:
            break
        c, col = cur[act], cols[act]
        if visited is not None:
            visited[start[act], col, c] = True
        dl = c_l[act] * t["dl_l"][c, col] + c_r[act] * t["dl_r"][c, col]
        dr = c_l[act] * t["dr_l"][c, col] + c_r[act] * t["dr_r"][c, col]
        down_plus, down_minus = dr < -tl, dl > tl
        done = ~(down_plus | down_minus)
        plus = np.where(down_plus & down_minus, -dr >= dl, down_plus)
        ta = np.where(plus, t["ta_p"][c, col], t["ta_m"][c, col]) & ~done
        if forbid:
            done |= ta
        else:
            cr[act] |= ta
        stop[act[done]] = c[done]
        keep = ~done
        act = act[keep]
        cur[act] = np.where(plus[keep], t["nxt_p"][c[keep], col[keep]],
                            t["nxt_m"][c[keep], col[keep]])
    new = np.where((stop < 0) | (stop == start) | t["degenerate"][cols], _UNSURE, stop)
    return new, cr


def _locate_by_roots(b: _Batch, table: _HopTable, walk: dict[str, np.ndarray],
                     xs: np.ndarray, jobs: list[tuple[int, int, float, float, tuple, tuple]],
                     s: float, forbid: bool, dipping: np.ndarray | None = None
                     ) -> dict[tuple[int, int], list[tuple[float, tuple]]]:
    """The changes of the hops of ``jobs`` ``(code, col, a, z, hop at a, hop at z)`` by the
    roots of the hop's conditions (:func:`_conditions`) instead of multisection
    (:func:`_multisect_hops`): the sorted changes ``[(opening, hop right of it)]`` per
    ``(code, col)``. One group of :class:`_Locator`, run to the end.

    A hop changes only where one of its conditions changes sign or at a four-point contact
    that involves a breakpoint its descent stands on (the breakpoints' order or a support
    vertex changes there; the conditions at those breakpoints jump). For each cell: the
    contacts involving the breakpoints visited at either end split the conditions they apply to
    into segments; the conditions of the node and at those breakpoints that change sign across a
    segment are solved for their roots (:func:`_roots`); the roots and contacts cut the cell, and
    the hop is evaluated in the middle of each piece and just inside its cuts. Where a piece's
    descent stands on a breakpoint of a contact not yet used, or on a breakpoint whose conditions
    were not solved, the cell is done again with it. A cell whose pieces do not end in the hops
    at its ends, and a change between a piece's middle and a probe inside a cut, are located by
    multisection."""
    loc = _Locator(b, walk, xs, [(table, s, dipping)], forbid)
    loc.add(0, jobs)
    out: dict[tuple[int, int], list[tuple[float, tuple]]] = {}
    while loc.pending:
        out.update(loc.step()[0])
    return out


class _Locator:
    """The hops' changes of jobs ``(code, col, a, z, hop at a, hop at z)`` of several groups
    (one per tilting palm: its hop table, tilt direction and dip flags), one pass of
    :func:`_locate_pass` per :meth:`step` over every job added since and every job to be done
    again (its pieces stood on breakpoints or four-point contacts not used yet; at most
    :data:`_CONTACT_PASSES` passes per job, then multisection). The multisection of the
    changes no cut marks waits for the step after which no job is to be done again (one
    multisection for the jobs of several steps: each of its rounds costs about as much for
    one bracket as for many); those jobs' changes are returned then."""

    def __init__(self, b: _Batch, walk: dict[str, np.ndarray], xs: np.ndarray,
                 groups: list[tuple[_HopTable, float, np.ndarray | None]], forbid: bool,
                 inner: tuple[dict, dict] | None = None) -> None:
        self.b, self.walk, self.xs, self.groups, self.forbid = b, walk, xs, groups, forbid
        self.inner = inner
        self.cf, self.c1, self.c2 = _four_point_contacts(b)
        # the contacts as Python tuples (opening, code, code): a job's contact list is made of them
        self.contact = list(zip(self.cf.tolist(), self.c1.tolist(), self.c2.tolist(),
                                strict=True))
        self.by_cell: dict[int, list[int]] = {}
        for t, i in enumerate((np.searchsorted(xs, self.cf) - 1).tolist()):
            self.by_cell.setdefault(i, []).append(t)
        self.nears = [grp[0].visited[:, :-1] | grp[0].visited[:, 1:] for grp in groups]
        # Lemma 9's balance openings of the tilting palm (the exit of a node reaches the end),
        # with the node whose exit it is, as contacts ``(x, c, c)`` per cell, sorted
        self.balance: list[dict[int, list[tuple[float, int, int]]]] = []
        for grp in groups:
            bal, bal_code = _balance_openings(b, grp[1])
            by: dict[int, list[tuple[float, int, int]]] = {}
            for x, c, i in zip(bal.tolist(), bal_code.tolist(),
                               (np.searchsorted(xs, bal) - 1).tolist(), strict=True):
                by.setdefault(i, []).append((x, c, c))
            self.balance.append(by)
        self.jobs: list[tuple[int, int, float, float, tuple, tuple]] = []
        self.gid: list[int] = []
        self.cand: list[np.ndarray] = []
        self.use: list[set[int]] = []
        self.dip: list[bool] = []
        self.passes: list[int] = []
        self.pending: list[int] = []
        # finished jobs whose changes wait for the multisection: changes by job, jobs the
        # roots did not locate, (job, bracket of a change no cut marks)
        self.held: dict[int, list[tuple[float, tuple]]] = {}
        self.failed: list[int] = []
        self.brackets: list[tuple[int, tuple]] = []

    def touching(self, js: Sequence[int], codes: np.ndarray) -> list[set[int]]:
        """Per job ``js[r]``: the four-point contacts in its cell of the breakpoints that
        ``codes[r]`` marks."""
        lists = [self.by_cell.get(self.jobs[j][1], ()) for j in js]
        counts = [len(ts) for ts in lists]
        out: list[set[int]] = [set() for _ in js]
        total = sum(counts)
        if total:
            row = np.repeat(np.arange(len(js)), counts)
            ts = np.fromiter(chain.from_iterable(lists), dtype=np.intp, count=total)
            hit = codes[row, self.c1[ts]] | codes[row, self.c2[ts]]
            for r, t in zip(row[hit].tolist(), ts[hit].tolist(), strict=True):
                out[r].add(t)
        return out

    def add(self, g: int, jobs: list[tuple[int, int, float, float, tuple, tuple]]) -> None:
        if not jobs:
            return
        dipping = self.groups[g][2]
        n, i = np.array([job[:2] for job in jobs], dtype=np.intp).T
        rows = self.nears[g][n, i]  # a new array: each job's row is its own
        dips = [True] * len(jobs) if dipping is None else dipping[n, i].tolist()
        first = len(self.jobs)
        new = range(first, first + len(jobs))
        self.jobs += jobs
        self.gid += [g] * len(jobs)
        self.cand += list(rows)
        self.use += self.touching(new, rows)
        self.dip += dips
        self.passes += [0] * len(jobs)
        self.pending += new

    def step(self) -> list[dict[tuple[int, int], list[tuple[float, tuple]]]]:
        """One pass over the pending jobs; returns the changes of the jobs finished, per group."""
        b, jobs, todo = self.b, self.jobs, self.pending
        outs: list[dict[tuple[int, int], list[tuple[float, tuple]]]] = [{} for _ in self.groups]
        self.pending = []
        if not todo:
            return outs
        s_job = np.array([self.groups[g][1] for g in self.gid], dtype=float)
        contact, balance, use, gid = self.contact, self.balance, self.use, self.gid
        contacts = []
        for j in todo:
            bal = balance[gid[j]].get(jobs[j][1], ())
            if use[j]:
                cj = [contact[t] for t in use[j]]
                cj += bal
                cj.sort()
            else:
                cj = list(bal)  # in the order sorted() gives (by opening, then code)
            contacts.append(cj)
        cand = np.array([self.cand[j] for j in todo])
        res, seen, inside = _locate_pass(
            b, self.walk, self.xs, [jobs[j] for j in todo], contacts, cand, s_job[todo],
            self.forbid, np.array([self.dip[j] for j in todo], dtype=bool), self.inner)
        # the jobs whose pieces stood on breakpoints whose conditions were not solved
        seen_rows = np.array(seen)
        grew = (seen_rows & ~cand).any(axis=1).tolist()
        touched = self.touching(todo, seen_rows)
        for j, r, v, ins, new_codes, near in zip(todo, res, seen, inside, grew, touched,
                                                 strict=True):
            self.passes[j] += 1
            extra = near - self.use[j]
            if extra or new_codes:
                if self.passes[j] >= _CONTACT_PASSES:
                    self.failed.append(j)
                else:
                    self.use[j] |= extra
                    self.cand[j] |= v
                    self.pending.append(j)
            elif r is None:
                self.failed.append(j)
            elif ins:
                self.held[j] = r
                self.brackets += [(j, br) for br in ins]
            else:
                outs[self.gid[j]][(jobs[j][0], jobs[j][1])] = r
        if self.pending:
            return outs
        work = [jobs[j] for j in self.failed] + [br for _, br in self.brackets]
        owner = self.failed + [j for j, _ in self.brackets]
        if work:
            found = _multisect_hops(b, work, s_job[np.array(owner, dtype=np.intp)], self.forbid,
                                    owner)
            for j in self.failed:
                outs[self.gid[j]][(jobs[j][0], jobs[j][1])] = found[j]
            for j, r in self.held.items():
                outs[self.gid[j]][(jobs[j][0], jobs[j][1])] = sorted(r + found[j],
                                                                     key=lambda c: c[0])
        self.held, self.failed, self.brackets = {}, [], []
        return outs


def _balance_openings(b: _Batch, s: float) -> tuple[np.ndarray, np.ndarray]:
    """Lemma 9's openings of the palm tilting in direction ``s`` (closed form, as in
    :func:`closed_form_openings`) and the node code of each (the edge flat on that palm whose
    exit reaches the end of the tilt there), sorted by opening; kept per part."""
    from .tilt import _lemma9_by_edge

    key = ("balance", s)
    hit = b.cache.get(key)
    if hit is None:
        palm = "left" if s < 0 else "right"
        x_all, edge = _lemma9_by_edge(b.part, palm)
        c_all = edge + (0 if palm == "left" else b.m)
        order = np.lexsort((c_all, x_all))
        hit = b.cache[key] = (x_all[order], c_all[order])
    return hit


#: Rounds of :func:`_locate_by_roots` adding the breakpoints and four-point contacts met by the
#: pieces' descents (a cell still growing after them is located by multisection).
_CONTACT_PASSES = 6


def _locate_pass(b: _Batch, walk: dict[str, np.ndarray], xs: np.ndarray,
                 jobs: list[tuple[int, int, float, float, tuple, tuple]],
                 contacts: list[list[tuple[float, int, int]]], cand: np.ndarray, s: Any,
                 forbid: bool,
                 dip_jobs: np.ndarray | None = None, inner: tuple[dict, dict] | None = None
                 ) -> tuple[list[list[tuple[float, tuple]] | None], list[np.ndarray], list[list]]:
    """One round of :func:`_locate_by_roots` with the given contacts per cell and the
    breakpoints whose conditions are solved (``cand[job, code]``): the changes
    ``[(opening, hop right of it)]`` per job that the cuts mark (None if the pieces do not end
    in the hops at the cell's ends), the codes the pieces' descents stood on, and per job the
    brackets ``(code, col, a, z, hop at a, hop at z)`` of changes that no cut marks (a piece
    whose hop just inside a cut differs from its middle; for :func:`_multisect_hops`). ``s``: the
    tilt direction, one for all jobs or one per job. ``inner``: the walk tables at
    :data:`_DIP_STEP` inside each cell's ends, if known (their data serve those points)."""
    m2 = 2 * b.m
    s_job = np.broadcast_to(np.asarray(s, dtype=float), (len(jobs),))
    nodes = np.array([job[0] for job in jobs], dtype=np.intp)
    # Each condition is split at the contacts where it may jump: the region conditions of the
    # job's node n at the four-point contacts of n (its support vertex on the other palm
    # changes there) and at its balance openings (its exit reaches the end: the re-settling
    # tilt switches to the end), the slope conditions at breakpoint c at those of n and of c
    # (c's support vertex, and the energy weights of n's hop); without sliding transfers all of
    # them also at the contacts of n's edge on the other palm (where the free sides of n's
    # region may change). A contact ``(x, c1, c2)`` with c1 < 0 splits every condition. All
    # contacts cut the pieces (the breakpoints' order, or another node's exit, changes there).
    # condition segments: job, breakpoint (-1: the region conditions), ends; a job without
    # contacts has one per condition, the whole cell
    cell_a = np.array([job[2] for job in jobs], dtype=float)
    cell_z = np.array([job[3] for job in jobs], dtype=float)
    free = np.array([not cj for cj in contacts], dtype=bool)
    fj = np.flatnonzero(free)
    pj_, pc_ = np.nonzero(cand & free[:, None])
    # the jobs with contacts: each condition split at the contacts that apply to it
    cj = np.flatnonzero(~free)
    cj_list = cj.tolist()
    n_per = [len(contacts[j]) for j in cj_list]
    ct_j = np.repeat(cj, n_per)
    n_ct = sum(n_per)
    ct = np.fromiter(chain.from_iterable(chain.from_iterable(contacts[j] for j in cj_list)),
                     dtype=float, count=3 * n_ct).reshape(-1, 3)
    ct_x, ct_1, ct_2 = ct[:, 0], ct[:, 1].astype(np.intp), ct[:, 2].astype(np.intp)
    # the cuts of each job's pieces (job, opening): its contacts but the balance openings of
    # other nodes, then the roots below
    cut = (ct_1 != ct_2) | (ct_1 == nodes[ct_j])
    cut_parts: list[tuple[np.ndarray, np.ndarray]] = [(ct_j[cut], ct_x[cut])]
    first_ct = np.zeros(len(jobs) + 1, dtype=np.intp)
    np.add.at(first_ct, ct_j + 1, 1)
    first_ct = np.cumsum(first_ct)
    qj, qc = np.nonzero(cand[cj])
    cond_j = np.concatenate([cj, cj[qj]])
    cond_c = np.concatenate([np.full(cj.size, -1, dtype=np.intp), qc])
    count = first_ct[cond_j + 1] - first_ct[cond_j]
    rep = np.repeat(np.arange(cond_j.size), count)
    ci = first_ct[cond_j[rep]] + np.arange(rep.size) - np.repeat(np.cumsum(count) - count,
                                                                   count)
    n_r, c_r = nodes[cond_j[rep]], cond_c[rep]
    applies = ((ct_1[ci] < 0) | (ct_1[ci] == n_r) | (ct_2[ci] == n_r) | (ct_1[ci] == c_r)
               | (ct_2[ci] == c_r))
    if forbid:
        # the free sides of n's region (a blocked sliding transfer ahead: n's edge flat at
        # the next breakpoint, its own on the other palm) change where that breakpoint passes
        # another one
        twin = (n_r + b.m) % m2
        applies |= (ct_1[ci] == twin) | (ct_2[ci] == twin)
    # boundaries of every condition: the cell's ends and the contacts that apply
    b_cond = np.concatenate([np.arange(cond_j.size), rep[applies], np.arange(cond_j.size)])
    b_x = np.concatenate([cell_a[cond_j], ct_x[ci[applies]], cell_z[cond_j]])
    b_end = np.concatenate([np.zeros(cond_j.size, dtype=np.intp),
                            np.ones(int(applies.sum()), dtype=np.intp),
                            np.full(cond_j.size, 2, dtype=np.intp)])
    order = np.lexsort((b_end, b_x, b_cond))
    b_cond, b_x = b_cond[order], b_x[order]
    same = b_cond[1:] == b_cond[:-1]
    p_, q_, k_ = b_x[:-1][same], b_x[1:][same], b_cond[:-1][same]
    seg_a_x = np.where(p_ == cell_a[cond_j[k_]], p_, p_ + FLICKER_WIDTH)
    seg_z_x = np.where(q_ == cell_z[cond_j[k_]], q_, q_ - FLICKER_WIDTH)
    keep = seg_z_x > seg_a_x
    cs_j, cs_c = cond_j[k_[keep]], cond_c[k_[keep]]
    cs_a, cs_z = seg_a_x[keep], seg_z_x[keep]
    sj = np.concatenate([fj, pj_, cs_j])
    seg_code = np.concatenate([np.full(fj.size, -1, dtype=np.intp), pc_, cs_c])
    x_a = np.concatenate([cell_a[fj], cell_a[pj_], cs_a])
    x_z = np.concatenate([cell_z[fj], cell_z[pj_], cs_z])
    # the points (job, opening) at which the conditions are evaluated, without repeats
    px, pj, (seg_a, seg_z) = _unique_points(sj, x_a, x_z)
    segn = nodes[sj]
    s_seg = s_job[sj]
    ns = sj.size
    reg_seg = np.flatnonzero(seg_code < 0)
    slo_seg = np.flatnonzero(seg_code >= 0)

    # the walk tables that hold openings of a job's cell: its ends (the grid) and the points
    # _DIP_STEP inside them (``inner``), as (table, its openings, column offset from the cell)
    job_col = np.array([job[1] for job in jobs], dtype=np.intp)
    ph_grid = _clamp(xs)
    on_tables: list[tuple[dict, np.ndarray, int]] = [(walk, ph_grid, 0), (walk, ph_grid, 1)]
    if inner is not None:
        in_lo, in_hi = _inner(ph_grid[:-1], ph_grid[1:])
        on_tables += [(inner[0], in_lo, 0), (inner[1], in_hi, 0)]
    terms_key = "region_terms_forbid" if forbid else "region_terms"

    def values_at(x_pts: np.ndarray, jobs_x: np.ndarray, reg_at: np.ndarray,
                  slope_at: np.ndarray, slope_code: np.ndarray
                  ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The conditions of the hops of the jobs ``jobs_x`` at ``x_pts`` (one point per job):
        the region conditions ``(len(reg_at), _DOWN_PLUS)`` at the points ``reg_at``, and
        _DOWN_PLUS and _DOWN_MINUS at the breakpoints ``slope_code`` at the points
        ``slope_at``; the support data and region terms from the walk tables at the openings
        they hold (the same values), computed at the others."""
        ph = _clamp(x_pts)
        n_x = nodes[jobs_x]
        # per point: the table holding its (clamped) opening (-1: none) and the column there
        which = np.full(ph.size, -1, dtype=np.intp)
        t_col = np.zeros(ph.size, dtype=np.intp)
        col_x = job_col[jobs_x]
        for t, (_, opens, off) in enumerate(on_tables):
            c = col_x + off
            hit = (which < 0) & (ph == opens[c])
            which[hit] = t
            t_col[hit] = c[hit]
        terms = [np.empty(ph.size) for _ in range(7)]
        todo = which < 0
        for t, (tab, _, _) in enumerate(on_tables):
            got = tab.get(terms_key)
            h = np.flatnonzero(which == t)
            if got is None:
                todo[h] = True
            elif h.size:
                flat = n_x[h] * tab["dl_l"].shape[1] + t_col[h]
                for dst, src in zip(terms, got, strict=True):
                    dst[h] = src[flat]
        o = np.flatnonzero(todo)
        if o.size:
            for dst, src in zip(terms, _region_terms(b, n_x[o], ph[o], forbid), strict=True):
                dst[o] = src
        region, _, c_l, c_r = _hop_state(b, n_x, ph, s_job[jobs_x], forbid, terms=tuple(terms))
        data = {name: np.empty(slope_at.size) for name in ("dl_l", "dr_l", "dl_r", "dr_r")}
        w_s, c_s = which[slope_at], t_col[slope_at]
        for t, (tab, _, _) in enumerate(on_tables):
            g = np.flatnonzero(w_s == t)
            if g.size:
                for name in data:
                    data[name][g] = tab[name][slope_code[g], c_s[g]]
        o = np.flatnonzero(w_s < 0)
        if o.size:
            _, dl_l, dr_l, dl_r, dr_r, *_ = _bp_data(b, slope_code[o], ph[slope_at[o]])
            for name, arr in (("dl_l", dl_l), ("dr_l", dr_l), ("dl_r", dl_r), ("dr_r", dr_r)):
                data[name][o] = arr
        plus, minus = _slope_values(b, c_l[slope_at], c_r[slope_at], data["dl_l"], data["dr_l"],
                                    data["dl_r"], data["dr_r"])
        return region[reg_at], plus, minus

    def ordered(*parts: tuple[np.ndarray, ...]) -> tuple[np.ndarray, ...]:
        """Columns ``(segment, column, ...)`` of several condition lists joined, ordered by
        segment, then column (the region kinds, then _DOWN_PLUS, then _DOWN_MINUS at each
        breakpoint)."""
        cols = [np.concatenate(c) for c in zip(*parts, strict=True)]
        order = np.lexsort((cols[1], cols[0]))
        return tuple(c[order] for c in cols)

    sl_code = seg_code[slo_seg]
    reg, plus, minus = values_at(px, pj, np.concatenate([seg_a[reg_seg], seg_z[reg_seg]]),
                                 np.concatenate([seg_a[slo_seg], seg_z[slo_seg]]),
                                 np.concatenate([sl_code, sl_code]))
    n_r, n_s = reg_seg.size, slo_seg.size
    reg_lo, reg_hi = reg[:n_r], reg[n_r:]
    # (first column, values at the lower ends, at the upper ends) of the slope conditions
    slopes = ((_DOWN_PLUS, plus[:n_s], plus[n_s:]),
              (_DOWN_PLUS + m2, minus[:n_s], minus[n_s:]))
    rs, rk = np.nonzero((reg_lo >= 0.0) != (reg_hi >= 0.0))
    found = [(reg_seg[rs], rk, reg_lo[rs, rk], reg_hi[rs, rk])]
    for first, f_a, f_b in slopes:
        q = np.flatnonzero((f_a >= 0.0) != (f_b >= 0.0))
        found.append((slo_seg[q], first + sl_code[q], f_a[q], f_b[q]))
    seg, cc, f_lo, f_hi = ordered(*found)
    r_lo, r_hi = x_a[seg], x_z[seg]
    # a condition of one sign at both ends of a segment that may change sign twice inside
    # (_dips): split at the dip when its value there has the other sign, else sampled for the
    # two sign changes; both are solved like the others
    # in the jobs whose cell _moving found a dip, and in those with a contact inside the cell
    # (a condition jumps there, so the cell's ends do not tell a dip inside a segment)
    dj = np.zeros(len(jobs), dtype=bool)
    dj[ct_j[(cell_a[ct_j] < ct_x) & (ct_x < cell_z[ct_j])]] = True
    if dip_jobs is not None:
        dj |= dip_jobs
    else:
        dj[:] = True
    ds = np.flatnonzero(dj[sj])
    if ds.size:
        lo_x, hi_x = x_a[ds], x_z[ds]
        in_a, in_z = _inner(_clamp(lo_x), _clamp(hi_x))
        # the inner points, without repeats (the segments of one job share most of them)
        ip_x, ip_j, (ia, iz) = _unique_points(sj[ds], in_a, in_z)
        d_reg = np.flatnonzero(seg_code[ds] < 0)
        d_slo = np.flatnonzero(seg_code[ds] >= 0)
        code_ds = seg_code[ds][d_slo]
        reg_in, plus_in, minus_in = values_at(
            ip_x, ip_j,
            np.concatenate([ia[d_reg], iz[d_reg]]), np.concatenate([ia[d_slo], iz[d_slo]]),
            np.concatenate([code_ds, code_ds]))
        nr, nsl = d_reg.size, d_slo.size
        ph_lo, ph_hi = _clamp(lo_x), _clamp(hi_x)
        ph_a, ph_z = _clamp(in_a), _clamp(in_z)
        width, step_a, step_b = ph_hi - ph_lo, ph_a - ph_lo, ph_hi - ph_z
        pos_r = np.full(ns, -1, dtype=np.intp)
        pos_r[reg_seg] = np.arange(n_r)
        pos_s = np.full(ns, -1, dtype=np.intp)
        pos_s[slo_seg] = np.arange(n_s)
        rr = pos_r[ds[d_reg]]
        flag, t_pts = _dips(reg_lo[rr], reg_in[:nr], reg_hi[rr], reg_in[nr:],
                            width[d_reg][:, None], step_a[d_reg][:, None],
                            step_b[d_reg][:, None])
        r, k = np.nonzero(flag)
        dipped = [(ds[d_reg][r], k, reg_lo[rr][r, k], reg_hi[rr][r, k], t_pts[r, k])]
        ss = pos_s[ds[d_slo]]
        for (first, f_a, f_b), f_in in zip(slopes, (plus_in, minus_in), strict=True):
            flag, t_pts = _dips(f_a[ss], f_in[:nsl], f_b[ss], f_in[nsl:], width[d_slo],
                                step_a[d_slo], step_b[d_slo])
            q = np.flatnonzero(flag)
            dipped.append((ds[d_slo][q], first + code_ds[q], f_a[ss][q], f_b[ss][q], t_pts[q]))
        d_seg, d_cc, fa, fb, t_d = ordered(*dipped)
        if d_seg.size:
            kind_d, code_d = _kind_code(d_cc, m2)
            xa, xb = x_a[d_seg], x_z[d_seg]
            crosses, near_zero, fm, xm = _at_dip(b, segn[d_seg], code_d, kind_d, xa, xb, t_d,
                                                 fa, fb, s_seg[d_seg], forbid)
            c = np.flatnonzero(crosses)
            seg = np.concatenate([seg, d_seg[c], d_seg[c]])
            cc = np.concatenate([cc, d_cc[c], d_cc[c]])
            r_lo = np.concatenate([r_lo, xa[c], xm[c]])
            r_hi = np.concatenate([r_hi, xm[c], xb[c]])
            f_lo = np.concatenate([f_lo, fa[c], fm[c]])
            f_hi = np.concatenate([f_hi, fm[c], fb[c]])
            z = np.flatnonzero(near_zero)
            if z.size:
                extra = _dip_brackets(b, segn[d_seg[z]], d_cc[z], xa[z], xb[z], fa[z], fb[z],
                                      s_seg[d_seg[z]], forbid)
                if extra[0].size:
                    seg = np.concatenate([seg, d_seg[z][extra[0]]])
                    cc = np.concatenate([cc, d_cc[z][extra[0]]])
                    r_lo, r_hi = np.concatenate([r_lo, extra[1]]), np.concatenate([r_hi, extra[2]])
                    f_lo, f_hi = np.concatenate([f_lo, extra[3]]), np.concatenate([f_hi, extra[4]])
    if seg.size:
        kind, code = _kind_code(cc, m2)
        nn, ss = segn[seg], s_seg[seg]

        def fun(x: np.ndarray, idx: np.ndarray) -> np.ndarray:
            return _conditions(b, nn[idx], code[idx], kind[idx], _clamp(x), ss[idx], forbid)

        lo_r, hi_r = _roots(fun, r_lo, r_hi, f_lo, f_hi)
        # each root's middle cuts; a bracket not converged is a sliver of its own
        wide = np.flatnonzero(hi_r - lo_r > LOCATE_TOL)
        cut_parts += [(sj[seg], 0.5 * (lo_r + hi_r)), (sj[seg][wide], lo_r[wide]),
                      (sj[seg][wide], hi_r[wide])]
    cut_j, cut_x = _merged_cuts(np.concatenate([c[0] for c in cut_parts]),
                                np.concatenate([c[1] for c in cut_parts]), cell_a, cell_z)
    # the pieces between a job's cell ends and its cuts (in order, job by job): between two
    # consecutive cuts every condition keeps its sign (up to a condition changing sign twice
    # there), so the hop is constant and the middle tells it; just inside each cut (not the
    # cell's ends) the hop is evaluated too
    n_jobs = len(jobs)
    n_cut = np.bincount(cut_j, minlength=n_jobs)
    n_piece = n_cut + 1
    piece_first = np.cumsum(n_piece) - n_piece
    ends_first = piece_first + np.arange(n_jobs)  # the ends of job j: a, its cuts, z
    ends = np.empty(int(n_piece.sum()) + n_jobs)
    ends[ends_first] = cell_a
    ends[ends_first + n_piece] = cell_z
    cut_first = np.cumsum(n_cut) - n_cut
    ends[ends_first[cut_j] + 1 + np.arange(cut_j.size) - cut_first[cut_j]] = cut_x
    piece_job = np.repeat(np.arange(n_jobs), n_piece)
    at = ends_first[piece_job] + np.arange(piece_job.size) - piece_first[piece_job]
    p_, q_ = ends[at], ends[at + 1]
    wide_piece = q_ - p_ > 4.0 * _EDGE_PROBE
    has_a = wide_piece & (p_ != cell_a[piece_job])
    has_z = wide_piece & (q_ != cell_z[piece_job])
    n_pts = 1 + has_a.astype(np.intp) + has_z
    im = np.cumsum(n_pts) - n_pts  # the middle's point, then the probes inside a and z
    ia, iz = im + 1, im + 1 + has_a
    pts = np.empty(int(n_pts.sum()))
    pts[im] = p_ + (q_ - p_) * 0.5
    pts[ia[has_a]] = p_[has_a] + _EDGE_PROBE
    pts[iz[has_z]] = q_[has_z] - _EDGE_PROBE
    first = im[piece_first]  # each job's first point (its points are contiguous)
    counts = np.add.reduceat(n_pts, piece_first)
    seen_pts = np.zeros((pts.size, m2), dtype=bool)
    ks = _point_hop_keys(b, np.repeat(nodes, counts), pts, np.repeat(s_job, counts), forbid,
                         seen_pts)
    seen = list(np.logical_or.reduceat(seen_pts, first, axis=0))
    # the hops as integers (equal keys, equal integers)
    ids: dict[tuple, int] = {}
    kid = np.array([ids.setdefault(k, len(ids)) for k in ks], dtype=np.intp)
    k_mid = kid[im]
    k_a = np.where(has_a, kid[np.where(has_a, ia, im)], k_mid)
    k_z = np.where(has_z, kid[np.where(has_z, iz, im)], k_mid)
    last_piece = piece_first + n_cut
    job_ok = ((k_mid[piece_first] == np.array([ids.get(job[4], -1) for job in jobs]))
              & (k_mid[last_piece] == np.array([ids.get(job[5], -1) for job in jobs])))
    ok_piece = job_ok[piece_job]
    # a change at a cut: the hop just inside it differs from the one just inside the cut on
    # the other side (the previous piece's)
    changed = np.zeros(piece_job.size, dtype=bool)
    changed[1:] = (k_a[1:] != k_z[:-1]) & (piece_job[1:] == piece_job[:-1])
    changed &= ok_piece
    results: list[list[tuple[float, tuple]] | None] = [
        [] if good else None for good in job_ok.tolist()]
    at_a = np.where(has_a, ia, im)
    for g, x, i_a in zip(np.flatnonzero(changed).tolist(), p_[changed].tolist(),
                         at_a[changed].tolist(), strict=True):
        results[piece_job[g]].append((x, ks[i_a]))
    # a piece whose hop just inside a cut differs from its middle holds a change that no cut
    # marks: its brackets between the two probes, for multisection (:class:`_Locator`)
    inside: list[list[tuple[int, int, float, float, tuple, tuple]]] = [[] for _ in jobs]
    at_z = np.where(has_z, iz, im)
    in_a = ok_piece & (k_a != k_mid)
    in_z = ok_piece & (k_mid != k_z)
    for g in np.flatnonzero(in_a | in_z).tolist():
        job = jobs[piece_job[g]]
        ins = inside[piece_job[g]]
        x_mid = float(pts[im[g]])
        if in_a[g]:
            ins.append((job[0], job[1], float(p_[g]) + _EDGE_PROBE, x_mid, ks[at_a[g]],
                        ks[im[g]]))
        if in_z[g]:
            ins.append((job[0], job[1], x_mid, float(q_[g]) - _EDGE_PROBE, ks[im[g]],
                        ks[at_z[g]]))
    return results, seen, inside


def _merged_cuts(cut_j: np.ndarray, cut_x: np.ndarray, cell_a: np.ndarray, cell_z: np.ndarray
                 ) -> tuple[np.ndarray, np.ndarray]:
    """The cuts ``(job, opening)`` inside their job's cell ``(cell_a, cell_z)``, sorted by job
    and opening, a cut within FLICKER_WIDTH of the previous one kept merged into it (their
    running midpoint: the model's flicker at one critical opening)."""
    inside = (cell_a[cut_j] < cut_x) & (cut_x < cell_z[cut_j])
    cut_j, cut_x = cut_j[inside], cut_x[inside]
    order = np.lexsort((cut_x, cut_j))
    cut_j, cut_x = cut_j[order], cut_x[order]
    close = (cut_j[1:] == cut_j[:-1]) & (cut_x[1:] - cut_x[:-1] <= FLICKER_WIDTH)
    if not close.any():
        return cut_j, cut_x
    # the jobs with close cuts, one by one (a running midpoint; rare)
    slow = np.unique(cut_j[1:][close])
    keep = ~np.isin(cut_j, slow)
    out_j, out_x = [cut_j[keep]], [cut_x[keep]]
    for j in slow.tolist():
        merged: list[float] = []
        for x in cut_x[cut_j == j].tolist():
            if merged and x - merged[-1] <= FLICKER_WIDTH:
                merged[-1] = 0.5 * (merged[-1] + x)
            else:
                merged.append(x)
        out_j.append(np.full(len(merged), j, dtype=np.intp))
        out_x.append(np.array(merged))
    cut_j, cut_x = np.concatenate(out_j), np.concatenate(out_x)
    order = np.lexsort((cut_x, cut_j))
    return cut_j[order], cut_x[order]


def _unique_points(job: np.ndarray, *xs: np.ndarray) -> tuple[np.ndarray, np.ndarray, list]:
    """The distinct points ``(job[i], x[i])`` over the arrays ``xs``: their openings, their
    jobs, and for each array the index of each of its points among them."""
    kj = np.concatenate([job] * len(xs))
    kx = np.concatenate(xs)
    order = np.lexsort((kx, kj))
    sj, sx = kj[order], kx[order]
    new = np.ones(kj.size, dtype=bool)
    new[1:] = (sj[1:] != sj[:-1]) | (sx[1:] != sx[:-1])
    inv = np.empty(kj.size, dtype=np.intp)
    inv[order] = np.cumsum(new) - 1
    n = job.size
    return sx[new], sj[new], [inv[k * n:(k + 1) * n] for k in range(len(xs))]


def _kind_code(cc: np.ndarray, m2: int) -> tuple[np.ndarray, np.ndarray]:
    """Condition kind and breakpoint code of the columns ``cc`` of :func:`_locate_pass`'s value
    rows (the region kinds, then _DOWN_PLUS and _DOWN_MINUS at each code)."""
    kind = np.where(cc < _DOWN_PLUS, cc, np.where(cc < _DOWN_PLUS + m2, _DOWN_PLUS, _DOWN_MINUS))
    code = np.where(cc < _DOWN_PLUS, 0, (cc - _DOWN_PLUS) % m2)
    return kind, code


#: Points per round at which :func:`_dip_brackets` samples a dipping condition (at least; a
#: few conditions share _ROOT_BUDGET points), and its rounds (each narrows the search to two
#: sample spacings around the smallest magnitude): a dip through zero wider than the cell /
#: 17^3 (~5e-6 rad) is found.
_DIP_POINTS = 16
_DIP_ROUNDS = 3


def _dip_brackets(b: _Batch, nodes: np.ndarray, cc: np.ndarray, lo: np.ndarray, hi: np.ndarray,
                  f_lo: np.ndarray, f_hi: np.ndarray, s: Any, forbid: bool
                  ) -> tuple[np.ndarray, ...]:
    """The two sign changes of conditions (columns ``cc`` of node ``nodes``' hop) that have
    the same sign (values ``f_lo``, ``f_hi``) at both ends of ``[lo, hi]`` and may dip through
    zero inside:
    sampled at _DIP_POINTS points, narrowed around the smallest magnitude while no sample has
    the other sign. Returns ``(which, lo, hi, f_lo, f_hi)``: two brackets per condition that
    dips through zero, ``which`` indexing the input rows."""
    kind, code = _kind_code(cc, 2 * b.m)
    s_row = np.broadcast_to(np.asarray(s, dtype=float), lo.shape)
    q = max(_DIP_POINTS, _ROOT_BUDGET // max(lo.size, 1))
    frac = np.arange(1, q + 1) / (q + 1)
    a, z = lo.astype(float).copy(), hi.astype(float).copy()
    fa, fz = f_lo.astype(float).copy(), f_hi.astype(float).copy()
    positive = f_lo >= 0.0
    act = np.arange(lo.size)
    found: list[tuple[int, float, float, float, float]] = []
    for _ in range(_DIP_ROUNDS):
        if act.size == 0:
            break
        pts = a[act, None] + frac[None, :] * (z[act] - a[act])[:, None]
        rows = np.repeat(act, q)
        fv = _conditions(b, nodes[rows], code[rows], kind[rows], _clamp(pts.ravel()),
                         s_row[rows], forbid).reshape(act.size, q)
        sg = np.where(positive[act], 1.0, -1.0)[:, None]
        mag = sg * fv
        other = mag < 0.0
        keep = []
        for r, i in enumerate(act.tolist()):
            xs_r = [float(a[i]), *pts[r].tolist(), float(z[i])]
            fs_r = [float(fa[i]), *fv[r].tolist(), float(fz[i])]
            neg = np.flatnonzero(other[r])
            if neg.size:
                i1, i2 = int(neg[0]) + 1, int(neg[-1]) + 1  # positions in xs_r
                found.append((i, xs_r[i1 - 1], xs_r[i1], fs_r[i1 - 1], fs_r[i1]))
                found.append((i, xs_r[i2], xs_r[i2 + 1], fs_r[i2], fs_r[i2 + 1]))
                continue
            j = int(np.argmin(mag[r])) + 1
            a[i], z[i] = xs_r[j - 1], xs_r[j + 1]
            fa[i], fz[i] = fs_r[j - 1], fs_r[j + 1]
            keep.append(i)
        act = np.array(keep, dtype=np.intp)
    if not found:
        return tuple(np.zeros(0, dtype=t) for t in (np.intp, float, float, float, float))
    which, b_lo, b_hi, v_lo, v_hi = (np.array(col) for col in zip(*found, strict=True))
    return which.astype(np.intp), b_lo, b_hi, v_lo, v_hi


#: Distance (rad) inside a cut at which :func:`_locate_pass` also evaluates a piece's hop, for
#: the breakpoints its descent stands on (the cell is done again with those not used yet): the
#: descent just past a root may stand on breakpoints that the piece's middle does not (a run
#: that ends inside the piece at a four-point contact of those breakpoints). Half of
#: MIN_INTERVAL_WIDTH: beyond the model's flicker at the cut (<= FLICKER_WIDTH), inside any run a
#: device can hold.
_EDGE_PROBE = 5e-7


def _closed_forms(b: _Batch, palm: str) -> np.ndarray:
    """:func:`closed_form_openings` of the batch's part, kept per part."""
    hit = b.cache.get(("closed-forms", palm))
    if hit is None:
        hit = b.cache[("closed-forms", palm)] = closed_form_openings(b.part, palm)
    return hit


_HOP_POINTS = 16
_DEBUG = False

#: Several changes of one hop within this width (rad) are one critical opening: right at it the
#: model's own tolerances (SLOPE_TOL on the slopes, the EVENT_STEP push of 1e-8 rad past an exit)
#: decide, and the decisions may alternate over ~1e-8 rad. Below MIN_INTERVAL_WIDTH (1e-6), so
#: no run a device could hold is lost.
FLICKER_WIDTH = 1e-7


#: Pieces per cell into which :func:`_bad_cells` splits every cell it examines (a few per graph):
#: its probes are then 1/16 of the cell apart.
_BAD_PIECES = 8


def _bad_cells(b: _Batch, starts: np.ndarray, bad: list[tuple[int, int]],
               refined: Sequence[dict], xs: np.ndarray, keys: list[list[Any]], forbid: bool
               ) -> dict[int, list[tuple[float, Any]]]:
    """The model's outcome changes inside cells ``(j, i)`` of start code ``starts[j]`` (its
    located hop changes ``refined[j]``, its outcome keys at the grid ``keys[j]``) whose chain
    the hops cannot follow (a hop that re-settles without moving). Between the located cuts of
    the cell's hops the outcome is taken from one batched model tilt in the middle and checked
    at both ends (2 * FLICKER_WIDTH inside); where two probes in a row differ inside a piece, or
    the last one differs from the cell's end, the change between them is located by
    multisection. All cells go in one batch, whichever palm their start is on.

    The hops do not decide the chain there (a hop on it depends on more than its node and the
    opening, at an end of the cell or inside), so the located cuts need not be the only openings
    where the outcome changes: the cell is also split into :data:`_BAD_PIECES`, and a change
    across such a split is located by multisection too."""
    pieces = []
    cuts_of: dict[tuple[int, int], list[float]] = {}  # the located cuts, per palm and column
    for j, i in bad:
        key = (id(refined[j]), i)
        cuts = cuts_of.get(key)
        if cuts is None:
            cuts = cuts_of[key] = sorted({c for (n, col), v in refined[j].items() if col == i
                                          for c, _ in v})
        a, z = float(xs[i]), float(xs[i + 1])
        pts = [(a, True), *((c, True) for c in cuts), (z, True)]
        extra = [(a + (z - a) * t / _BAD_PIECES, False) for t in range(1, _BAD_PIECES)]
        pts = sorted(pts + extra)
        pieces += [(j, i, p, q, real) for (p, real), (q, _) in zip(pts[:-1], pts[1:], strict=True)
                   if q > p]
    eps = 2.0 * FLICKER_WIDTH
    probe = np.array([[0.5 * (p + q), min(p + eps, 0.5 * (p + q)), max(q - eps, 0.5 * (p + q))]
                      for _, _, p, q, _ in pieces]).ravel()
    pc = np.repeat(starts[[p[0] for p in pieces]], 3)
    pk = _keys(b, pc, *_batched(b, pc, probe, forbid))
    # the probes in order through each cell: a change between two probes either side of a cut
    # is put at the cut; one inside a piece, or at the cell's end, is located by multisection
    # of the model's outcome between those two probes
    out: dict[int, list[tuple[float, Any]]] = {}
    brackets: list[tuple[int, float, float, Any, Any]] = []
    last: dict[tuple[int, int], tuple[float, Any]] = {}
    for t, (j, i, p, _, real) in enumerate(pieces):
        k_mid, k_a, k_z = pk[3 * t], pk[3 * t + 1], pk[3 * t + 2]
        xm, xa, xz = probe[3 * t], probe[3 * t + 1], probe[3 * t + 2]
        x_left, left = last.get((j, i), (float(xs[i]), keys[j][i]))
        if k_a != left:
            if real:
                out.setdefault(j, []).append((p, k_a))
            else:
                brackets.append((j, x_left, float(xa), left, k_a))
        if k_mid != k_a:
            brackets.append((j, float(xa), float(xm), k_a, k_mid))
        if k_z != k_mid:
            brackets.append((j, float(xm), float(xz), k_mid, k_z))
        last[(j, i)] = (float(xz), k_z)
    for (j, i), (x, key) in last.items():
        if key != keys[j][i + 1]:
            brackets.append((j, x, float(xs[i + 1]), key, keys[j][i + 1]))
    if brackets:
        for j, ch in enumerate(_multisect(b, starts, brackets, starts.size, forbid)):
            out.setdefault(j, []).extend((x, right) for x, _, right in ch)
    return out


def _hop_partitions(part: Part, b: _Batch, nodes: list[tuple[int, str]], sliding: bool,
                    lo_lim: float) -> dict[tuple[int, str], tuple[Any, ...]]:
    """The partitions of ``nodes`` from the tabulated hops (module docstring), each elementary
    interval checked by one batched model tilt at its midpoint; a node whose check fails is
    partitioned by the batched tilt alone (:func:`_partitions`)."""
    from .tilt import MIN_INTERVAL_WIDTH, _finish_runs

    forbid = not sliding
    out: dict[tuple[int, str], tuple[Any, ...]] = {}
    xs = _hop_grid(b, lo_lim)
    k = xs.size
    pending: list[tuple[tuple[int, str], list[list[Any]]]] = []
    # the walk tables do not depend on the device mode: kept per part and grid (with the terms
    # derived from them per mode)
    tables = b.cache.get(("walk", lo_lim))
    if tables is None:
        tables = b.cache[("walk", lo_lim)] = (
            _walk_tables(b, _clamp(xs)), tuple(_walk_tables(b, ph)
                                               for ph in _inner(_clamp(xs[:-1]), _clamp(xs[1:]))))
    walk, (inner_lo, inner_hi) = tables
    inner = (inner_lo, inner_hi)
    palms: list[dict[str, Any]] = []
    for palm in ("left", "right"):
        mine = [n for n in nodes if n[1] == palm]
        if not mine:
            continue
        s = -1.0 if palm == "left" else 1.0
        table = _HopTable(b, _clamp(xs), s, forbid, walk)
        starts = np.array([e + (0 if palm == "left" else b.m) for e, _ in mine])
        final, crossed, unsure, hist = _compose(b, table, starts, s)
        if unsure.any():
            jj, ii = np.nonzero(unsure)
            f2, c2, ok2 = _batched(b, starts[jj], xs[ii], forbid)
            final[jj, ii] = np.where(ok2, f2, _NONE)
            crossed[jj, ii] = c2
        keys = _keys_of(b, starts, final, crossed)
        moving, dipping = _moving(b, table, walk, xs, s, forbid, inner)
        # cells whose outcome may change inside: the keys differ at the ends, or a hop on the
        # chain at either end may change inside
        on_chain = np.zeros((starts.size, k, 2 * b.m), dtype=bool)
        for h in hist:
            jj, ii = np.nonzero(h >= 0)
            on_chain[jj, ii, h[jj, ii]] = True
        chain_moves = ((on_chain[:, :-1] | on_chain[:, 1:]) & moving.T[None, :, :]).any(axis=2)
        # a start whose chain the hops do not follow to its end at a cell's end (the outcome
        # there is the model's): nothing tells whether the chain changes inside, so the cell
        # is examined
        unknown = {(int(j), int(i)) for j, i in zip(*np.nonzero(unsure[:, :-1] | unsure[:, 1:]),
                                                     strict=True)}
        cells = [(j, i) for j in range(starts.size) for i in range(k - 1)
                 if keys[j][i] != keys[j][i + 1] or chain_moves[j, i] or (j, i) in unknown]
        need: set[tuple[int, int]] = set()
        if cells:
            cj, ci = np.array(cells, dtype=np.intp).T
            rows, nodes_ = np.nonzero((on_chain[cj, ci] | on_chain[cj, ci + 1]) & moving[:, ci].T)
            need = set(zip(nodes_.tolist(), ci[rows].tolist(), strict=True))
        palms.append({"mine": mine, "s": s, "table": table, "starts": starts, "keys": keys,
                      "moving": moving, "moving_cols": moving.T.tolist(),  # per column
                      "dipping": dipping, "need": need, "todo": list(cells),
                      "refined": {}, "ends": {j: [] for j in range(starts.size)},
                      "bad": set()})
    # both palms' hops located together, one pass per round over the jobs the cells need and
    # those to be done again (fewer, larger batches; a cell waits for the jobs it needs)
    loc = _Locator(b, walk, xs, [(pm["table"], pm["s"], pm["dipping"]) for pm in palms], forbid,
                   inner)
    for pm in palms:
        pm["added"] = set()
    xs_list = xs.tolist()
    for _ in range(4 * b.m + 4 + _CONTACT_PASSES):
        for g, pm in enumerate(palms):
            table = pm["table"]
            jobs = table.jobs([(n, i) for n, i in sorted(pm["need"] - pm["added"])
                               if (n, i) not in pm["refined"]], xs_list)
            pm["added"] |= {(job[0], job[1]) for job in jobs}
            loc.add(g, jobs)
        for pm, got in zip(palms, loc.step(), strict=True):
            pm["refined"].update(got)
        for pm in palms:
            cols = pm["moving_cols"]
            pm["need"] = set()
            again = []
            for j, i in pm["todo"]:
                ok, found = _subcells(b, pm["table"], pm["refined"], int(pm["starts"][j]), i,
                                      float(xs[i]), float(xs[i + 1]), cols[i], pm["need"])
                if not ok:
                    again.append((j, i))
                elif found is None:
                    pm["bad"].add((j, i))
                else:
                    pm["ends"][j] += found
            pm["todo"] = again
        if not any(pm["todo"] for pm in palms) and not loc.pending:
            break
    # the cells the hops cannot follow, of both palms in one batch (the start's code gives the
    # tilting palm)
    first = np.cumsum([0] + [pm["starts"].size for pm in palms])
    bad_all = [(int(first[g]) + j, i) for g, pm in enumerate(palms)
               for j, i in sorted(pm["bad"] | set(pm["todo"]))]
    if bad_all:
        owner = [(pm, j) for pm in palms for j in range(pm["starts"].size)]
        by_start = _bad_cells(b, np.concatenate([pm["starts"] for pm in palms]), bad_all,
                              [pm["refined"] for pm, _ in owner], xs,
                              [pm["keys"][j] for pm, j in owner], forbid)
        for jg, changes in by_start.items():
            pm, j = owner[jg]
            pm["ends"][j] += changes
    for pm in palms:
        keys, ends = pm["keys"], pm["ends"]
        for j, (e, p) in enumerate(pm["mine"]):
            runs: list[list[Any]] = [[lo_lim, None, keys[j][0]]]
            for c, key_right in sorted(ends[j], key=lambda x: x[0]):
                runs[-1][1] = c
                runs.append([c, None, key_right])
            runs[-1][1] = math.pi
            pending.append(((e, p), [r for r in runs if r[1] > r[0]] or runs[-1:]))
    # one model tilt (batched) per elementary interval, at its midpoint
    mids, owners = [], []
    for n, runs in pending:
        for r in runs:
            mids.append(0.5 * (r[0] + r[1]))
            owners.append(n)
    if mids:
        codes = np.array([e + (0 if p == "left" else b.m) for e, p in owners])
        kk = _keys(b, codes, *_batched(b, codes, np.array(mids), forbid))
        pos = 0
        for n, runs in pending:
            good = True
            for r in runs:
                if kk[pos] != r[2] and _DEBUG:
                    print("CHECK FAILS", n, r, "model", kk[pos])
                # a sliver (narrower than MIN_INTERVAL_WIDTH, given to its neighbours by
                # _finish_runs) lies within the model's flicker at a critical opening: its
                # midpoint tells nothing
                good &= kk[pos] == r[2] or r[1] - r[0] < MIN_INTERVAL_WIDTH
                pos += 1
            if good:
                out[n] = _finish_runs(_snap(b, runs, n[1]))
            else:
                out[n] = ()
    redo = [n for n in nodes if not out.get(n)]
    if redo:
        for n, redone in zip(redo, _partitions(part, b, redo, sliding, lo_lim), strict=True):
            out[n] = redone
    return out


#: A grid opening closer than this (rad) to a closed-form critical opening is moved off it
#: (:func:`_hop_grid`): right at a critical opening the model decides by its own tolerances (a
#: four-point contact, where the hops of several nodes change at once), so the hops tabulated
#: there would not be the hops of the cells on either side. Many times FLICKER_WIDTH.
GRID_CLEARANCE = 1e-5


def _hop_grid(b: _Batch, lo_lim: float) -> np.ndarray:
    """The openings at which the hops are tabulated: both ends of ``[lo_lim, pi]`` (evaluated
    at the model's limits there) and the centres of :data:`HOP_GRID` equal cells, a centre
    within :data:`GRID_CLEARANCE` of a closed-form critical opening of either palm moved off it
    by a quarter (or an eighth) of a cell. Symmetric parts put their critical openings on
    simple fractions of pi (the regular 64-gon's four-point contacts at odd multiples of
    pi / 64, centres of a 96-cell grid among them); other parts almost never need a move, and
    the partitions do not depend on the grid (``examples/grid_check.py``)."""
    cell = (math.pi - lo_lim) / HOP_GRID
    mids = lo_lim + (np.arange(HOP_GRID) + 0.5) * cell
    cf = np.unique(np.concatenate([_closed_forms(b, "left"), _closed_forms(b, "right")]))

    def clearance(x: np.ndarray) -> np.ndarray:
        i = np.searchsorted(cf, x)
        below, above = cf[np.maximum(i - 1, 0)], cf[np.minimum(i, cf.size - 1)]
        return np.minimum(np.abs(x - below), np.abs(x - above))

    if cf.size:
        bad = np.flatnonzero(clearance(mids) < GRID_CLEARANCE)
        for frac in (0.25, -0.25, 0.125, -0.125):
            if bad.size == 0:
                break
            moved = lo_lim + (bad + 0.5 + frac) * cell
            ok = clearance(moved) >= GRID_CLEARANCE
            mids[bad[ok]] = moved[ok]
            bad = bad[~ok]
    return np.concatenate([[lo_lim], mids, [math.pi]])


def _snap(b: _Batch, runs: list[list[Any]], palm: str) -> list[list[Any]]:
    """Inner run ends moved to a closed-form critical opening within SNAP_TOL."""
    if len(runs) < 2:
        return runs
    cf = _closed_forms(b, palm)
    ends = [r[1] for r in runs[:-1]]  # snapping moves an end and the next start, no other end
    for r, nxt, c, i in zip(runs[:-1], runs[1:], ends, np.searchsorted(cf, ends).tolist(),
                            strict=True):
        near = [float(cf[n]) for n in (i - 1, i) if 0 <= n < cf.size
                and abs(float(cf[n]) - c) <= SNAP_TOL]
        if near:
            r[1] = nxt[0] = min(near, key=lambda x: abs(x - c))
    return runs


def _subcells(b: _Batch, table: _HopTable, refined: dict, start: int, i: int, a: float,
              z: float, moving: list, need: set) -> tuple[bool, list | None]:
    """The outcome changes of the chain from ``start`` inside the cell ``(a, z)`` (column i to
    i + 1) from the located hop changes; (False, None) when a node whose hop may change in the
    cell (``moving[node]``) is not located yet (added to ``need``), (True, None) when the chain
    is not conclusive.

    The chain's outcome changes only where the hop of a node on it changes: the cell is cut at
    the located changes of the nodes the chains pass, first those at the cell's ends, then any
    node a piece's chain reaches as well."""

    col_next, col_crossed, col_last, fin = table.columns(i)
    ref_get = refined.get  # (node, column) -> its located changes [(opening, hop right of it)]
    key_of: dict[tuple[int, bool], tuple] = {}
    involved: set[int] = set()
    frontier = {start}
    steps = 8 * b.m + 8
    for _ in range(2 * b.m + 2):
        involved |= frontier
        cut_set: set[float] = set()
        for n in involved:
            for c, _ in ref_get((n, i), ()):
                cut_set.add(c)
        pts = [a, *sorted(cut_set), z]
        keys = []
        reached: set[int] = set()
        for lo, hi in zip(pts[:-1], pts[1:], strict=True):
            x = 0.5 * (lo + hi)
            node, crossed, final = start, False, None
            for _ in range(steps):
                reached.add(node)
                ch = ref_get((node, i))
                if ch is None and moving[node]:
                    need.add((node, i))
                    return False, None
                nx, cr, last = col_next[node], col_crossed[node], col_last[node]
                if ch:  # the hop at x: the grid column's, or the last located change below x
                    for c, right in ch:
                        if c < x:
                            nx, cr, last = right
                if nx == _TERMINAL:
                    final = fin[node]
                    break
                if nx < 0:
                    return True, None
                crossed |= cr
                node = nx
                if last:
                    reached.add(node)
                    final = fin[node]
                    break
            if final is None:
                return True, None
            k = key_of.get((final, crossed))
            if k is None:
                k = key_of[(final, crossed)] = _key_of(b, start, final, crossed)
            keys.append(k)
        frontier = {n for n in reached - involved if (n, i) in refined}
        if not any(ref_get((n, i)) for n in frontier):
            # no new node's hop changes in the cell: another round would cut the cell at the
            # same points and walk the same chains
            break
    found = [(pts[n + 1], keys[n + 1]) for n in range(len(keys) - 1) if keys[n] != keys[n + 1]]
    return True, found
