r"""The exact partition of the openings by pure-tilt outcome, and the batched event-driven tilt.

For a node ``(edge, palm)`` the outcome of the pure tilt
(:func:`quasistatic.palms.tilt.tilt_outcome`) is a piecewise constant function of the opening
:math:`\phi`. It changes only at *critical openings*, where one discrete decision of the
event-driven tilt changes:

* a region boundary meets the tilt: the exit tilt :math:`\beta_{exit}(\phi)` of the node the part
  rests on (the end of its region's tilt interval, closed form per opening, Thm. 5,
  :func:`quasistatic.palms.regions.tilt_range`) equals a boundary of the region of a breakpoint
  the descent from there passes (an equilibrium of :math:`U(\theta)` appears or vanishes);
* the exit reaches the end of the tilt: the part balances on a vertex with the landing palm
  horizontal, :math:`\phi = \phi^\star_k` of a node of the tilting palm (Lemma 9's opening,
  :math:`\phi^\star_k = \pi/2 - \gamma_k`, closed form);
* two breakpoints coincide (a four-point contact: edge i flat on the left palm and edge j on the
  right), which changes a support vertex and the order of the pieces of :math:`U`:
  :math:`\phi = \alpha_i - \alpha_j - \pi \pmod{2\pi}` (closed form, independent of the tilt).

The tilt is a chain of *hops* (:mod:`quasistatic.palms.hops`): a part resting on node n (any
edge, either palm) stays until the exit end of n's region interval, then descends :math:`U` to
the next node. The hops of all 2m nodes are tabulated on a grid of openings per palm and every
start node's outcome follows by composition. Each decision of a hop is the sign of a continuous
condition of the opening; inside a grid cell a hop changes only where one of them changes sign
(found by its root, to :data:`LOCATE_TOL`) or at a four-point contact, and the chains are
composed again between those openings, so runs narrower than a grid cell are found too. Ends
within :data:`SNAP_TOL` of a closed-form critical opening are put at it. Then ONE model tilt per
elementary interval (at its midpoint, batched) checks its outcome; a node whose check fails is
partitioned by the batched tilt on :data:`PARTITION_GRID` openings alone.
Of the nodes of one orbit of the part's rotation group only one is partitioned; the others
follow by moving every edge index (:func:`tilt_partitions`).

:func:`batched_tilt` is the model's event-driven tilt for many openings at once (the decisions
of :func:`quasistatic.palms.tilt.tilt_outcome` on numpy arrays; a few stragglers finish in the
scalar code).

>>> from quasistatic.part import builtin_part
>>> rect = builtin_part("rectangle-3x2")
>>> [(round(iv.lo, 4), round(iv.hi, 4), iv.to_edge, iv.to_palm)
...  for iv in tilt_partition(rect, 0, "left")]
[(0.0, 0.9828, 2, 'right'), (0.9828, 2.1588, 1, 'right'), (2.1588, 3.1416, 0, 'right')]
"""

from __future__ import annotations

import gc
import math
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any, NamedTuple

import numpy as np

from ..part import Part
from .energy import (
    ANGLE_TOL,
    REST_TOL,
    SLOPE_TOL,
    TRACK_TOL,
    _Cone,
    _Geometry,
    _pick_resting,
)
from .energy import _descend as _scalar_descend
from .manipulator import BETA_TOL, check_palm
from .symmetry import rotation_symmetry

__all__ = [
    "PARTITION_GRID",
    "MULTISECTION_POINTS",
    "LOCATE_TOL",
    "SNAP_TOL",
    "MERGE_TOL",
    "batched_tilt",
    "closed_form_openings",
    "tilt_partition",
]

#: Openings per node at which the batched tilt brackets the changes of outcome (uniform in
#: [phi_min, pi]): one batched evaluation. A change pair closer than pi / PARTITION_GRID (~0.006
#: rad) that returns to the same outcome could be stepped over; the plan margin (0.05 rad) is
#: larger, and the validating executor is the backstop.
PARTITION_GRID = 512

#: Points per bracket and round of the multisection that locates a change (each round shrinks
#: every bracket by this factor + 1; all brackets of a node are refined in one batched call).
MULTISECTION_POINTS = 24

#: A change of outcome is located to this bracket width (rad): below tilt.CRITICAL_TOL (1e-9),
#: the accuracy of the probing route, and far above the ~1e-15 round-off of the closed forms.
LOCATE_TOL = 1e-10

#: A located change within this (rad) of a closed-form critical opening (Lemma 9's balance
#: opening, a four-point contact) is that opening: the multisection brackets it to LOCATE_TOL,
#: and the model's tolerances (SLOPE_TOL, BETA_TOL, EVENT_STEP ~1e-8 of a push) move the
#: model's switch by far less than 1e-7 from the exact geometric value.
SNAP_TOL = 1e-6

_TWO_PI = 2.0 * math.pi

#: Closed-form openings closer than this (rad) are one (the round-off of two formulas for the
#: same opening, e.g. 2 pi / 3 of the triangle as a Lemma 9 opening and a four-point contact).
MERGE_TOL = 1e-12

#: Below this many unfinished columns the batched loops hand them to the scalar code (the same
#: decisions; a handful of columns costs less one by one than as arrays).
_SCALAR_TAIL = 3


class _Batch:
    """Per-part arrays for the batched tilt (columns are openings/elements)."""

    def __init__(self, part: Part) -> None:
        geo = _Geometry(part)
        self.part = part
        self.cache: dict[Any, Any] = {}
        self.geo = geo
        self.m = geo.m
        # the coordinates as (m, 1) columns (views of the geometry's), for the products with
        # rows of directions
        self.rx, self.ry = geo.rx[:, None], geo.ry[:, None]
        self.jx, self.jy = geo.jx[:, None], geo.jy[:, None]
        self.alpha = geo.alpha
        self.alpha2 = np.concatenate([geo.alpha, geo.alpha])
        self.size = geo.size
        self.tie = ANGLE_TOL * geo.size
        self.tol = SLOPE_TOL * geo.size
        self.left_code = np.arange(2 * self.m) < self.m
        normals = _wrap(geo.alpha - 0.5 * math.pi)  # outward normal of edge e (vertex e to e + 1)
        self.n_order = np.argsort(normals, kind="stable")
        self.n_sorted = normals[self.n_order]
        # for _support_at: the vertex arrays padded with _WINDOW wrapped entries at both ends
        # (entry t is vertex (t - _WINDOW) mod m), and the support vertex of each sorted normal
        # position as a padded index (position m, past the last normal, is position 0)
        self.vert_w = (np.arange(self.m + 2 * _WINDOW) - _WINDOW) % self.m
        self.r0w, self.r1w = geo.rx[self.vert_w], geo.ry[self.vert_w]
        self.j0w, self.j1w = geo.jx[self.vert_w], geo.jy[self.vert_w]
        self.n_order_w = np.append(self.n_order, self.n_order[0]) + _WINDOW
        # the support data of each node's own palm (its edge flat there: a fixed direction)
        self.own = _support_at(self, self.alpha2 - 0.5 * math.pi)


def _wrap(x: np.ndarray) -> np.ndarray:
    """``x`` wrapped into (-pi, pi] (in place on a fresh array: the same values as
    ``where(y <= 0, y + 2 pi, y) - pi`` with ``y = fmod(x + pi, 2 pi)``)."""
    y = np.fmod(x + math.pi, _TWO_PI)
    y += (y <= 0.0) * _TWO_PI
    y -= math.pi
    return y


def _half_opening(phi: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    r"""The half-opening :math:`d = (\pi - \phi) / 2` of the cone of opening :math:`\phi`,
    :math:`\sin d`, and the energy weights' denominator :math:`k = 2 \sin(\phi / 2) \sin d`
    (:func:`_weights`)."""
    d = 0.5 * (math.pi - phi)
    sd = np.sin(d)
    return d, sd, 2.0 * np.sin(0.5 * phi) * sd


def _weights(d: np.ndarray, k: np.ndarray, beta: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    r"""The energy weights of the two palms at tilt :math:`\beta`:
    :math:`c_L = \sin(d + \beta) / k`, :math:`c_R = \sin(d - \beta) / k`
    (:func:`_half_opening`); :math:`U' = c_L d_L + c_R d_R` from the palms' support
    derivatives."""
    return np.sin(d + beta) / k, np.sin(d - beta) / k


class _Cones:
    """Cone arrays: palm angles, normals, weights (energy._Cone for each column)."""

    __slots__ = ("phi", "beta", "psi_l", "psi_r", "nlx", "nly", "nrx", "nry", "c_l", "c_r")

    def __init__(self, phi: np.ndarray, beta: np.ndarray) -> None:
        self.phi, self.beta = phi, beta
        self.psi_l = 0.5 * (math.pi + phi) + beta
        self.psi_r = 0.5 * (math.pi - phi) + beta
        self.nlx, self.nly = np.sin(self.psi_l), -np.cos(self.psi_l)
        self.nrx, self.nry = -np.sin(self.psi_r), np.cos(self.psi_r)
        delta, _, k = _half_opening(phi)
        self.c_l, self.c_r = _weights(delta, k, beta)

    def take(self, idx: np.ndarray) -> _Cones:
        out = _Cones.__new__(_Cones)
        for name in _Cones.__slots__:
            setattr(out, name, getattr(self, name)[idx])
        return out


def _bp(b: _Batch, c: _Cones, code: np.ndarray) -> np.ndarray:
    """Breakpoint of node ``code`` (edge + m * [right palm]) in each cone (wrapped)."""
    left = code < b.m
    a = b.alpha2[code]
    return _wrap(np.where(left, c.psi_l + math.pi - a, c.psi_r - a))


def _all_bps(b: _Batch, c: _Cones) -> np.ndarray:
    raw = np.concatenate([c.psi_l[None, :] + math.pi - b.alpha[:, None],
                          c.psi_r[None, :] - b.alpha[:, None]])
    return np.mod(raw + math.pi, _TWO_PI) - math.pi


def _one_sided(b: _Batch, nx: np.ndarray, ny: np.ndarray, theta: np.ndarray
               ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """energy._one_sided per column: (s, left/right derivative, active vertex left/right)."""
    cs, sn = np.cos(theta), np.sin(theta)
    mx = -(cs * nx + sn * ny)
    my = -(-sn * nx + cs * ny)
    g = b.rx * mx + b.ry * my
    smax = g.max(axis=0)
    ties = g >= smax - b.tie
    d = b.jx * mx + b.jy * my
    dmin = np.where(ties, d, np.inf)
    dmax = np.where(ties, d, -np.inf)
    kl = dmin.argmin(axis=0)
    kr = dmax.argmax(axis=0)
    cols = np.arange(theta.size)
    return smax, dmin[kl, cols], dmax[kr, cols], kl, kr


def _slopes(b: _Batch, c: _Cones, theta: np.ndarray) -> tuple[np.ndarray, ...]:
    r"""energy._slopes per column without U itself: (U'(theta-), U'(theta+), active vertices
    below on the left and right palm, above on the left and right palm). In the part frame the
    direction :math:`-R(\theta)^T n_P` is at the angle :math:`\psi_L + \pi/2 - \theta` for the
    left palm and :math:`\psi_R - \pi/2 - \theta` for the right one (:func:`_support_at`)."""
    n = theta.size
    dl, dr, kl, kr = _support_at(b, np.concatenate([c.psi_l + 0.5 * math.pi - theta,
                                                    c.psi_r - 0.5 * math.pi - theta]))
    return (c.c_l * dl[:n] + c.c_r * dl[n:], c.c_l * dr[:n] + c.c_r * dr[n:],
            kl[:n], kl[n:], kr[:n], kr[n:])


def _alpha_order(b: _Batch) -> tuple[np.ndarray, np.ndarray]:
    """The edges in the order of their directions mod 2 pi, and those directions (cached per
    part)."""
    hit = b.cache.get("alpha_order")
    if hit is None:
        a = np.mod(b.alpha, _TWO_PI)
        order = np.argsort(a, kind="stable")
        hit = b.cache["alpha_order"] = (order, a[order])
    return hit


#: The candidates of the bisection in :func:`_next_bp_of`: the edge found and its neighbours.
_NEIGHBOURS = np.array([-1, 0, 1])


def _next_edges(b: _Batch, offs: np.ndarray, theta: np.ndarray, direction: np.ndarray
                ) -> np.ndarray:
    """The candidates for the next breakpoint beyond ANGLE_TOL from ``theta`` in ``direction``
    (+1 / -1) on each palm, whose breakpoints are ``offs[palm] - alpha_e`` (mod 2 pi): the edge
    found by bisection of the sorted edge directions and its two neighbours, ``(palm,
    candidate, column)``. The caller compares their exact distances."""
    order, a_sorted = _alpha_order(b)
    t = np.mod(np.mod(offs - theta, _TWO_PI) - direction * ANGLE_TOL, _TWO_PI)
    k = np.searchsorted(a_sorted, t, side="right") - (direction > 0)
    return order[(k[:, None, :] + _NEIGHBOURS[None, :, None]) % b.m]


def _next_bp_of(b: _Batch, c: _Cones, theta: np.ndarray, direction: np.ndarray) -> np.ndarray:
    """The next breakpoint of the cones (:func:`_all_bps`) beyond ANGLE_TOL from ``theta`` in
    ``direction`` (a full turn if none), without all 2m of them: on
    each palm the breakpoints lie in the cyclic order of the edge directions, so the next one
    follows by bisection of the sorted directions; it and its two neighbours are compared by the
    exact distances, which makes the result that of the minimum over all 2m."""
    offs = np.stack([c.psi_l + math.pi, c.psi_r])  # (palm, column)
    e = _next_edges(b, offs, theta, direction)
    bp = np.mod(offs[:, None, :] - b.alpha[e] + math.pi, _TWO_PI) - math.pi
    d = np.mod(direction * (bp - theta), _TWO_PI)
    best = np.where(d > ANGLE_TOL, d, np.inf).min(axis=(0, 1))
    return np.where(np.isfinite(best), theta + direction * best, theta + direction * _TWO_PI)


def _edge_flat(b: _Batch, psi_l: np.ndarray, psi_r: np.ndarray, edge: np.ndarray,
               theta: np.ndarray) -> np.ndarray:
    """Whether ``edge`` lies flat on either palm (palm angles ``psi_l``, ``psi_r``) at
    ``theta``, elementwise (energy._edge_flat_at)."""
    a = b.alpha[edge]
    bl = _wrap(psi_l + math.pi - a)
    br = _wrap(psi_r - a)
    return (np.abs(_wrap(theta - bl)) <= REST_TOL) | (np.abs(_wrap(theta - br)) <= REST_TOL)


def _transfer_ahead(b: _Batch, c: _Cones, theta: np.ndarray, direction: np.ndarray,
                    kl: np.ndarray, kr: np.ndarray) -> np.ndarray:
    """energy._transfer_ahead per column: the edge kl bridges the hinge (kr follows it), lies
    flat on a palm at theta, and again at the next breakpoint (tested in that order, each on
    the columns the previous test kept)."""
    out = kr == (kl + 1) % b.m
    i = np.flatnonzero(out)
    if i.size:
        flat = _edge_flat(b, c.psi_l[i], c.psi_r[i], kl[i], theta[i])
        out[i] = flat
        i = i[flat]
    if i.size:
        ci = c.take(i)
        nxt = _next_bp_of(b, ci, theta[i], direction[i])
        out[i] = _edge_flat(b, ci.psi_l, ci.psi_r, kl[i], nxt)
    return out


def _descend(b: _Batch, c: _Cones, theta: np.ndarray, forbid: bool
             ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """energy._descend per column: (final theta, sliding transfer crossed, ok)."""
    n = theta.size
    final = theta.copy()
    crossed = np.zeros(n, dtype=bool)
    ok = np.ones(n, dtype=bool)
    idx = np.arange(n)
    th = theta.copy()
    cc = c
    for _ in range(4 * 2 * b.m + 4):
        if idx.size <= _SCALAR_TAIL:
            for j, t in zip(idx.tolist(), th.tolist(), strict=True):  # the scalar descent
                final[j], cr = _scalar_descend(b.geo, _Cone(float(c.phi[j]), float(c.beta[j])),
                                               t, forbid)
                crossed[j] |= cr
            idx = idx[:0]
            break
        dl, dr, kl_l, kl_r, kr_l, kr_r = _slopes(b, cc, th)
        down_plus, down_minus = dr < -b.tol, dl > b.tol
        done = ~(down_plus | down_minus)
        direction = np.where(down_plus & down_minus, np.where(-dr >= dl, 1.0, -1.0),
                             np.where(down_plus, 1.0, -1.0))
        kl = np.where(direction > 0, kr_l, kl_l)
        kr = np.where(direction > 0, kr_r, kl_r)
        ta = np.zeros(idx.size, dtype=bool)
        go = ~done
        if go.any():
            g = np.flatnonzero(go)
            ta[g] = _transfer_ahead(b, cc.take(g), th[g], direction[g], kl[g], kr[g])
        if forbid:
            done = done | ta
        else:
            crossed[idx] |= ta & go
        final[idx[done]] = _wrap(th[done])
        keep = ~done
        kept = cc.take(np.flatnonzero(keep))
        th = _next_bp_of(b, kept, th[keep], direction[keep])
        idx = idx[keep]
        cc = kept
    if idx.size:
        ok[idx] = False  # pragma: no cover - the scalar descent raises here
    return final, crossed, ok


def _resting(b: _Batch, c: _Cones, theta: np.ndarray, prefer_left: np.ndarray) -> np.ndarray:
    """energy._resting (TRACK_TOL) per column as a node code, -1 for none."""
    bps = _all_bps(b, c)
    near = np.abs(np.mod(bps - theta + math.pi, _TWO_PI) - math.pi) <= TRACK_TOL
    count = near.sum(axis=0)
    code = np.where(count == 0, -1, near.argmax(axis=0))
    for j in np.flatnonzero(count > 1):  # four-point contacts: the scalar rule
        cone = _Cone(float(c.phi[j]), float(c.beta[j]))
        cands = [(int(k) % b.m, "left" if k < b.m else "right") for k in np.flatnonzero(near[:, j])]
        pick = _pick_resting(cone, cands, "left" if prefer_left[j] else "right")
        code[j] = -1 if pick is None else pick[0] + (0 if pick[1] == "left" else b.m)
    return code


def _nonneg(p: np.ndarray, q: np.ndarray, d: np.ndarray, tol: np.ndarray, cd: np.ndarray,
            sd: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``regions._nonneg_interval(p, q, -d, d, tol)`` per column: (valid, lo, hi); the same
    crossings of -tol (``a -+ arccos(-tol / R)`` shifted by 0 or +-2 pi), the same midpoint
    tests (at the ends ``p cd -+ q sd`` with ``cd, sd = cos d, sin d``: cos is even and sin
    odd, bit for bit)."""
    lo, hi = -d, d
    r = np.hypot(p, q)
    has = r > tol
    a = np.arctan2(q, p)
    w = np.arccos(np.where(has, -tol / np.where(has, r, 1.0), 0.0))
    # each crossing's representative in [-pi, pi] (a - w in (-2 pi, pi/2], a + w in
    # (-pi/2, 2 pi]: c, c + 2 pi or c - 2 pi, the values the scalar loop tries); only that one
    # can lie in (lo, hi), inside (-pi/2, pi/2)
    za, zb = a - w, a + w
    za = np.where(za < -math.pi, za + _TWO_PI, za)
    zb = np.where(zb > math.pi, zb - _TWO_PI, zb)
    ia = has & (lo < za) & (za < hi)
    ib = has & (lo < zb) & (zb < hi)
    z1 = np.where(ia & (~ib | (za <= zb)), za, np.where(ib, zb, np.inf))
    z2 = np.where(ia & ib, np.maximum(za, zb), np.inf)
    n1, n2 = ia | ib, ia & ib
    # pieces [lo, e1], [e1, e2], [e2, hi] between the sorted cuts (empty where a cut is missing)
    e1 = np.where(n1, z1, hi)
    e2 = np.where(n2, z2, hi)

    def f(x: np.ndarray) -> np.ndarray:
        return p * np.cos(x) + q * np.sin(x) >= -tol

    k1 = f(0.5 * (lo + e1))
    k2 = n1 & f(0.5 * (e1 + e2))
    k3 = n2 & f(0.5 * (e2 + hi)) if n2.any() else n2  # two crossings: nearly closed cones
    out_lo = np.where(k1, lo, np.where(k2, e1, e2))
    out_hi = np.where(k3, hi, np.where(k2, e2, e1))
    any_keep = k1 | k2 | k3
    pc, qs = p * cd, q * sd
    v_lo, v_hi = pc - qs >= -tol, pc + qs >= -tol
    out_lo = np.where(any_keep, out_lo, np.where(v_lo, lo, hi))
    out_hi = np.where(any_keep, out_hi, np.where(v_lo, lo, hi))
    valid = any_keep | v_lo | v_hi
    return valid, out_lo, out_hi


#: Vertices on each side of the support vertex found by angle that :func:`_support_at` compares
#: (the tie rule of ``energy._one_sided`` among them); a tie reaching the window's end (a run of
#: nearly collinear hull vertices) is resolved over all vertices.
_WINDOW = 2
_WINDOW_OFFSETS = np.arange(-_WINDOW, _WINDOW + 1)[:, None]
_WINDOW_ROWS = np.arange(2 * _WINDOW + 1)[:, None]


#: Margin (x the part's size) by which the support vertex found by angle must exceed both its
#: neighbours' g, beyond the tie tolerance, for :func:`_support_at` to take it alone: far above
#: the round-off of g (a few ulp of the size), so that the whole window would find no other
#: vertex within the tie either (along a convex hull g is unimodal: the vertices two steps away
#: are below the larger neighbour).
_ALONE_MARGIN = 1e-12


def _support_at(b: _Batch, ang: np.ndarray) -> tuple[np.ndarray, ...]:
    r"""``energy._one_sided`` for the direction :math:`u(A)` in the part frame (``ang`` = A):
    ``(dl, dr, kl, kr)`` of :math:`g_k = r_k \cdot u(A)`, :math:`d_k = (J r_k) \cdot u(A)`.

    The support vertex is the one whose normal cone holds A (vertex e lies between the outward
    normals of edges e - 1 and e), found by bisection on the sorted normals. Where its g exceeds
    both neighbours' by more than the tie tolerance (plus :data:`_ALONE_MARGIN`), no other
    vertex is within the tie and both one-sided derivatives are vertex e's; elsewhere the tie
    rule runs on the vertices within :data:`_WINDOW` of it (:func:`_support_window`)."""
    a = _wrap(ang)
    ew = b.n_order_w.take(np.searchsorted(b.n_sorted, a))  # support vertex e, padded: e + W
    ux, uy = np.cos(a), np.sin(a)
    g_e = b.r0w.take(ew) * ux + b.r1w.take(ew) * uy
    g_nb = np.maximum(b.r0w.take(ew - 1) * ux + b.r1w.take(ew - 1) * uy,
                      b.r0w.take(ew + 1) * ux + b.r1w.take(ew + 1) * uy)
    near = np.flatnonzero(g_e - g_nb <= b.tie + _ALONE_MARGIN * b.size)
    dl = b.j0w.take(ew) * ux + b.j1w.take(ew) * uy
    dr = dl.copy()
    kl = b.vert_w.take(ew)
    kr = kl.copy()
    if near.size:
        dl[near], dr[near], kl[near], kr[near] = _support_window(b, ew[near], ux[near],
                                                                 uy[near])
    return dl, dr, kl, kr


def _support_window(b: _Batch, ew: np.ndarray, ux: np.ndarray, uy: np.ndarray
                    ) -> tuple[np.ndarray, ...]:
    """:func:`_support_at` by the tie rule of ``energy._one_sided`` on the vertices within
    :data:`_WINDOW` of the support vertex (padded index ``ew``) for the directions ``(ux,
    uy)``; a tie reaching the window's end is resolved over all vertices."""
    ks = ew[None, :] + _WINDOW_OFFSETS  # padded indices of e - W .. e + W
    g = b.r0w.take(ks) * ux + b.r1w.take(ks) * uy
    smax = g.max(axis=0)
    ties = g >= smax - b.tie
    d = b.j0w.take(ks) * ux + b.j1w.take(ks) * uy
    dmin = np.where(ties, d, np.inf)
    dmax = np.where(ties, d, -np.inf)
    dl, dr = dmin.min(axis=0), dmax.max(axis=0)
    # the first window row attaining each: argmin / argmax along axis 0, which numpy would run
    # column by column
    il = np.where(dmin == dl, _WINDOW_ROWS, _WINDOW_ROWS.size).min(axis=0)
    ir = np.where(dmax == dr, _WINDOW_ROWS, _WINDOW_ROWS.size).min(axis=0)
    # vertex e + (i - W) mod m of window row i: padded index e + W + i - W
    kl, kr = b.vert_w.take(ew + (il - _WINDOW)), b.vert_w.take(ew + (ir - _WINDOW))
    wide = ties[0] | ties[-1]
    if wide.any():
        w = np.flatnonzero(wide)
        mx, my = ux[w][None, :], uy[w][None, :]
        gw = b.rx * mx + b.ry * my
        tw = gw >= gw.max(axis=0) - b.tie
        dw = b.jx * mx + b.jy * my
        dmn, dmx = np.where(tw, dw, np.inf), np.where(tw, dw, -np.inf)
        kl[w], kr[w] = dmn.argmin(axis=0), dmx.argmax(axis=0)
        dl[w], dr[w] = dmn.min(axis=0), dmx.max(axis=0)
    return dl, dr, kl, kr


def _bp_data(b: _Batch, code: np.ndarray, phi: np.ndarray) -> tuple[np.ndarray, ...]:
    r"""The breakpoint of node ``code`` at opening ``phi`` (tilt 0) and the one-sided support
    derivatives there, ``(theta, dl_l, dr_l, dl_r, dr_r, kl_l, kr_l, kl_r, kr_r)``: they do not
    depend on the tilt (tilting turns the palms and the part together).

    In the part frame the direction :math:`-R(\theta)^T n_P` is at a fixed angle: edge i flat on
    the left palm gives :math:`\alpha_i - \pi/2` for the left palm and
    :math:`\alpha_i + \pi/2 - \phi` for the right one; edge j flat on the right palm gives
    :math:`\alpha_j - \pi/2` for the right palm and :math:`\alpha_j + \pi/2 + \phi` for the left.
    """
    left = code < b.m
    a = b.alpha2[code]
    other = np.where(left, a + 0.5 * math.pi - phi, a + 0.5 * math.pi + phi)
    o_dl, o_dr, o_kl, o_kr = (x[code] for x in b.own)
    dl, dr, kl, kr = _support_at(b, other)
    dl_l, dl_r = np.where(left, o_dl, dl), np.where(left, dl, o_dl)
    dr_l, dr_r = np.where(left, o_dr, dr), np.where(left, dr, o_dr)
    kl_l, kl_r = np.where(left, o_kl, kl), np.where(left, kl, o_kl)
    kr_l, kr_r = np.where(left, o_kr, kr), np.where(left, kr, o_kr)
    psi_l0, psi_r0 = 0.5 * (math.pi + phi), 0.5 * (math.pi - phi)
    th = _wrap(np.where(left, psi_l0 + math.pi - a, psi_r0 - a))
    return th, dl_l, dr_l, dl_r, dr_r, kl_l, kr_l, kl_r, kr_r


class _StayTerms(NamedTuple):
    """:func:`_stay_terms`: the half-opening ``d``, the slope tolerance ``tol``, the two
    sinusoids ``(pa, qa)``, ``(pb, qb)``, the energy weights' denominator ``k`` and
    ``cd, sd = cos d, sin d``."""

    d: np.ndarray
    tol: np.ndarray
    pa: np.ndarray
    qa: np.ndarray
    pb: np.ndarray
    qb: np.ndarray
    k: np.ndarray
    cd: np.ndarray
    sd: np.ndarray


def _stay_terms(phi: np.ndarray, dl_l: np.ndarray, dr_l: np.ndarray, dl_r: np.ndarray,
                dr_r: np.ndarray, size: float) -> _StayTerms:
    r"""The two sinusoids of the region's conditions in beta and the energy weights'
    denominator (:class:`_StayTerms`). ``U'(-) <= 0`` is
    ``pa cos(beta) + qa sin(beta) >= -tol`` and ``U'(+) >= 0`` is ``pb cos + qb sin >= -tol``
    (``x sin(d + beta) + y sin(d - beta) = (x + y) sin d cos beta + (x - y) cos d sin beta``;
    :math:`k = 2 \sin(\phi / 2) \sin d`, :func:`_half_opening`)."""
    d, sd, k = _half_opening(phi)
    cd = np.cos(d)
    tol = SLOPE_TOL * size * k
    return _StayTerms(d, tol, -(dl_l + dl_r) * sd, -(dl_l - dl_r) * cd, (dr_l + dr_r) * sd,
                      (dr_l - dr_r) * cd, k, cd, sd)


def _nonneg_pair(pa: np.ndarray, qa: np.ndarray, pb: np.ndarray, qb: np.ndarray, d: np.ndarray,
                 tol: np.ndarray, cd: np.ndarray, sd: np.ndarray) -> tuple[np.ndarray, ...]:
    """:func:`_nonneg` of a region's two sinusoids (``U'(-) <= 0``: ``pa, qa``; ``U'(+) >= 0``:
    ``pb, qb``; one half-opening ``d``, ``cd, sd = cos d, sin d``) in one call:
    ``(valid_a, lo_a, hi_a, valid_b, lo_b, hi_b)``."""
    n = d.size

    def both(x: np.ndarray, y: np.ndarray) -> np.ndarray:
        return np.concatenate([x, y])

    v, x0, x1 = _nonneg(both(pa, pb), both(qa, qb), both(d, d), both(tol, tol), both(cd, cd),
                        both(sd, sd))
    return v[:n], x0[:n], x1[:n], v[n:], x0[n:], x1[n:]


def _stay_from(t: _StayTerms, free_minus: np.ndarray, free_plus: np.ndarray
               ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The region interval ``(valid, lo, hi)`` from its terms ``t``; a free side (a blocked
    sliding transfer ahead) imposes no slope condition."""
    d = t.d
    va, a0, a1, vb, b0, b1 = _nonneg_pair(t.pa, t.qa, t.pb, t.qb, d, t.tol, t.cd, t.sd)
    va, a0, a1 = va | free_minus, np.where(free_minus, -d, a0), np.where(free_minus, d, a1)
    vb, b0, b1 = vb | free_plus, np.where(free_plus, -d, b0), np.where(free_plus, d, b1)
    lo, hi = np.maximum(a0, b0), np.minimum(a1, b1)
    valid = va & vb & ~(lo > hi + BETA_TOL)
    return valid, lo, np.maximum(lo, hi)


def _stay(b: _Batch, code: np.ndarray, phi: np.ndarray, forbid: bool
          ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """regions._stay_interval per column (openings below pi - FLAT_TOL): (valid, lo, hi)."""
    th, dl_l, dr_l, dl_r, dr_r, bl_l, ab_l, bl_r, ab_r = _bp_data(b, code, phi)
    free_minus, free_plus = _free_sides(b, phi, th, (bl_l, bl_r), (ab_l, ab_r), forbid)
    return _stay_from(_stay_terms(phi, dl_l, dr_l, dl_r, dr_r, b.size), free_minus, free_plus)


def _free_sides(b: _Batch, phi: np.ndarray, th: np.ndarray, below: tuple, above: tuple,
                forbid: bool) -> tuple[np.ndarray, np.ndarray]:
    """Whether the piece ahead of the breakpoint ``th`` is a blocked sliding transfer, going
    down (``below``: the active vertices there) and up (``above``); none without ``forbid``."""
    n = phi.size
    if not forbid:
        return np.zeros(n, dtype=bool), np.zeros(n, dtype=bool)
    c = _Cones(phi, np.zeros_like(phi))
    return (_transfer_ahead(b, c, th, -np.ones(n), *below),
            _transfer_ahead(b, c, th, np.ones(n), *above))


def _exit_step(valid: np.ndarray, lo: np.ndarray, hi: np.ndarray, d: np.ndarray, s: float
               ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The event of a hop in direction ``s`` from the region interval ``[lo, hi]`` (tilts up to
    ``s d`` at the end): (stays to the end, re-settling tilt ``nb``, whether that is the end)."""
    from .tilt import EVENT_STEP

    b_end = s * d
    exit_b = np.where(np.asarray(s) > 0, hi, lo)  # s: a scalar or one direction per element
    stays = valid & ((exit_b - b_end) * s >= 0.0)
    nb = exit_b + s * EVENT_STEP
    last = (nb - b_end) * s >= 0.0
    return stays, np.where(last, b_end, nb), last


def _batched(b: _Batch, code0: np.ndarray, phis: np.ndarray, forbid: bool
             ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """tilt._model_tilt per column: (final node code, crossed, ok)."""
    from .tilt import EVENT_STEP, FLAT_PHI_MARGIN, MIN_MODEL_OPENING, _tilt_events

    phi = np.where(math.pi - phis <= FLAT_PHI_MARGIN, math.pi - FLAT_PHI_MARGIN, phis)
    phi = np.maximum(phi, MIN_MODEL_OPENING)
    start_left = code0 < b.m
    s = np.where(start_left, -1.0, 1.0)
    d = 0.5 * (math.pi - phi)
    beta = -s * d
    b_end = s * d
    cone = _Cones(phi, beta)
    theta, crossed, ok = _descend(b, cone, _bp(b, cone, code0), forbid)
    node = _resting(b, cone, theta, start_left)
    push = np.full(phi.size, EVENT_STEP)
    done_scalar = np.zeros(phi.size, dtype=bool)  # finished (and relabelled) by the scalar loop
    idx = np.flatnonzero(node >= 0)
    for _ in range(8 * b.m + 8):
        if idx.size <= _SCALAR_TAIL:
            for j in idx.tolist():  # the scalar event loop
                nd0 = int(node[j])
                t = _tilt_events(b.geo, float(phi[j]), float(s[j]), float(beta[j]),
                                 (nd0 % b.m, "left" if nd0 < b.m else "right"), float(push[j]),
                                 bool(crossed[j]), forbid, [], 8 * b.m + 8)
                crossed[j] = t.crossed
                node[j] = -1 if t.final is None else t.final[0] + (
                    0 if t.final[1] == "left" else b.m)
                done_scalar[j] = True
            idx = idx[:0]
            break
        nd, ph, bb, ss, be = node[idx], phi[idx], beta[idx], s[idx], b_end[idx]
        valid, lo, hi = _stay(b, nd, ph, forbid)
        inside = valid & (lo - BETA_TOL <= bb) & (bb <= hi + BETA_TOL)
        exit_b = np.where(ss < 0, lo, hi)
        stays = inside & ((exit_b - be) * ss >= 0.0)
        nb = np.where(inside, exit_b, bb) + ss * push[idx]
        nb = np.where((nb - be) * ss > 0.0, be, nb)
        go = ~stays
        gi = idx[go]
        if gi.size:
            cg = _Cones(ph[go], nb[go])
            th, cr, okg = _descend(b, cg, _bp(b, cg, nd[go]), forbid)
            crossed[gi] |= cr
            ok[gi] &= okg
            new = _resting(b, cg, th, nd[go] < b.m)
            changed = new != nd[go]
            push[gi] = np.where(changed, EVENT_STEP, 10.0 * push[gi])
            node[gi] = new
            beta[gi] = nb[go]
            cont = (new >= 0) & (nb[go] != be[go])
            idx = gi[cont]
        else:
            idx = gi
    if idx.size:
        ok[idx] = False  # pragma: no cover - more events than the scalar loop allows
    has = (node >= 0) & ~done_scalar
    if has.any():
        i = np.flatnonzero(has)
        ce = _Cones(phi[i], b_end[i])
        fin = _resting(b, ce, _bp(b, ce, node[i]), node[i] < b.m)
        relabel = (fin >= 0) & (fin % b.m != node[i] % b.m)
        node[i[relabel]] = fin[relabel]
    return node, crossed, ok


def batched_tilt(part: Part, edge: int, palm: str, openings: Any, *,
                 sliding_transfer: bool = True) -> list[tuple[int | None, str | None, str]]:
    """The event-driven pure tilt of the model at every opening of ``openings`` (one batch).

    Returns ``(to_edge, to_palm, kind)`` per opening (kind ``"transfer"``,
    ``"sliding-transfer"`` or ``"blocked"``; ``(None, None, "balanced")`` where the batch is not
    conclusive), the same decisions as :func:`quasistatic.palms.tilt.tilt_outcome` without its
    knife-edge probe.
    """
    b = _Batch(part)
    p = check_palm(palm)
    phis = np.asarray(openings, dtype=float).ravel()
    code0 = np.full(phis.size, int(edge) + (0 if p == "left" else b.m))
    return _keys(b, code0, *_batched(b, code0, phis, not sliding_transfer))


def _keys(b: _Batch, code0: np.ndarray, node: np.ndarray, crossed: np.ndarray, ok: np.ndarray
          ) -> list[tuple[int | None, str | None, str]]:
    out: list[tuple[int | None, str | None, str]] = []
    for c0, n, cr, good in zip(code0.tolist(), node.tolist(), crossed.tolist(), ok.tolist(),
                               strict=True):
        if n < 0 or not good:
            out.append((None, None, "balanced"))
            continue
        q = "left" if n < b.m else "right"
        p = "left" if c0 < b.m else "right"
        kind = "blocked" if q == p else ("sliding-transfer" if cr else "transfer")
        out.append((n % b.m, q, kind))
    return out


def four_point_contacts(alpha: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    r"""The four-point contacts in (0, pi) of a part with edge angles ``alpha``: the openings
    :math:`\phi = \alpha_i - \alpha_j - \pi \pmod{2\pi}` and the edges ``i`` (flat on the left
    palm) and ``j`` (flat on the right) whose breakpoints meet there."""
    i, j = np.meshgrid(np.arange(alpha.size), np.arange(alpha.size), indexing="ij")
    phi = np.mod(alpha[i] - alpha[j] - math.pi, _TWO_PI).ravel()
    keep = (phi > 0.0) & (phi < math.pi)
    return phi[keep], i.ravel()[keep], j.ravel()[keep]


def closed_form_openings(part: Part, palm: str) -> np.ndarray:
    r"""The closed-form critical openings of tilts from ``palm``, sorted, in (0, pi).

    * Lemma 9's :math:`\phi^\star_k` of every edge on the tilting palm (the part balances on
      vertex k with the landing palm horizontal: the exit of that node reaches the tilt's end);
    * the four-point contacts :math:`\phi = \alpha_i - \alpha_j - \pi \pmod{2\pi}` (edge i flat
      on the left palm and edge j on the right: support vertices and piece order change).

    Values within :data:`MERGE_TOL` of each other are one opening (the same opening from two
    formulas, as 2 pi / 3 of the triangle from two edges and as a four-point contact), given by
    the smallest of them.
    """
    from .tilt import lemma9_values

    p = check_palm(palm)
    v = np.unique(np.concatenate([lemma9_values(part, p),
                                  four_point_contacts(_Geometry(part).alpha)[0]]))
    if v.size == 0:
        return v
    keep = np.concatenate([[True], np.diff(v) > MERGE_TOL])
    return v[keep]


def tilt_partition(part: Part, edge: Any, palm: Any, *, sliding_transfer: bool = True,
                   min_opening: Any = 0.0) -> tuple[Any, ...]:
    r"""The exact partition of :math:`[\phi_{min}, \pi]` into maximal runs of equal tilt outcome.

    Returns the sorted :class:`quasistatic.palms.tilt.TiltInterval` runs (open at their inner
    ends, the critical openings; runs narrower than ``tilt.MIN_INTERVAL_WIDTH`` given to their
    neighbours, as the probing route does). The ends are the critical openings of the module
    docstring: every change of the model's outcome is bracketed on :data:`PARTITION_GRID`
    openings by the batched event-driven tilt, located by multisection to :data:`LOCATE_TOL` and
    snapped to a closed-form opening (:func:`closed_form_openings`) within :data:`SNAP_TOL`; each
    elementary interval's outcome is the model's at the samples inside it.

    Parameters
    ----------
    part:
        The part.
    edge:
        Start edge (stable, else :class:`~quasistatic.errors.InputError`).
    palm:
        ``"left"`` (clockwise tilt) or ``"right"`` (counterclockwise tilt).
    sliding_transfer:
        Whether the device lets an edge slide across the hinge.
    min_opening:
        Device limit :math:`\phi_{min} \in [0, \pi)` (rad).
    """
    from .tilt import _min_opening, check_stable_edge

    e = check_stable_edge(part, edge)
    p = check_palm(palm)
    return tilt_partitions(part, [(e, p)], sliding_transfer=sliding_transfer,
                           min_opening=_min_opening(min_opening))[(e, p)]


def tilt_partitions(part: Part, nodes: Any, *, sliding_transfer: bool = True,
                    min_opening: float = 0.0) -> dict[tuple[int, str], tuple[Any, ...]]:
    """:func:`tilt_partition` of several ``(stable edge, palm)`` nodes, computed in one batch
    (as the transition graph needs them); cached per part.

    A part with a non-trivial rotation group (:func:`quasistatic.palms.symmetry.rotation_symmetry`:
    a rotation about the CG maps edge i onto edge i + shift) looks the same to the device from
    (e, P) and (e + shift, P): only one node per orbit is partitioned, the others get its runs
    with every outcome edge moved by the shift."""
    sliding = bool(sliding_transfer)
    lo_lim = float(min_opening)
    b = _batch_of(part)
    cache = b.cache.setdefault("partitions", {})
    want = [(int(e), str(p)) for e, p in nodes]
    todo = [n for n in dict.fromkeys(want) if (n, sliding, lo_lim) not in cache]
    if todo:
        from .hops import _hop_partitions

        # one node per orbit of the rotation group, the others by moving every edge index
        rep = {n: _representative(b, n) for n in todo}
        first = [r for r in dict.fromkeys(r for r, _ in rep.values())
                 if (r, sliding, lo_lim) not in cache]
        if first:
            with _cyclic_gc_paused():
                found = _hop_partitions(part, b, first, sliding, lo_lim)
            for n, runs in found.items():
                cache[(n, sliding, lo_lim)] = runs
        for n, (r, off) in rep.items():
            if n != r:
                cache[(n, sliding, lo_lim)] = _shifted(cache[(r, sliding, lo_lim)], off, b.m)
    return {n: cache[(n, sliding, lo_lim)] for n in want}


@contextmanager
def _cyclic_gc_paused() -> Iterator[None]:
    """Pause Python's cyclic garbage collector for the block and restore its state after.

    The exact partition allocates a great many small containers (hop keys, pieces, contact
    tuples), so the collector would walk the whole heap several times per partition (about 3 %
    of a round 40-gon's instructions); the partition makes no reference cycles (reference
    counting frees its objects: a collection right after the partitions of three parts, both
    device modes, finds nothing unreachable), and a cycle made elsewhere meanwhile is collected
    once the collector runs again. A collector that was already disabled stays disabled."""
    was_enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if was_enabled:
            gc.enable()


def _representative(b: _Batch, node: tuple[int, str]) -> tuple[tuple[int, str], int]:
    """``(representative, offset)``: the node of ``node``'s orbit under the rotation group
    (:func:`quasistatic.palms.symmetry.rotation_symmetry`) with the smallest edge index, and the
    edge offset that maps it to ``node``."""
    hit = b.cache.get("symmetry")
    if hit is None:
        hit = b.cache["symmetry"] = rotation_symmetry(b.part)
    order, shift = hit
    e, p = node
    orbit = [((e - k * shift) % b.m, k) for k in range(order)]
    e0 = min(o for o, _ in orbit)
    return (e0, p), (e - e0) % b.m


def _shifted(runs: tuple[Any, ...], offset: int, m: int) -> tuple[Any, ...]:
    """The partition ``runs`` of a node mapped by a rotation of the part onto itself that moves
    every edge index by ``offset``: the same openings, every outcome edge moved by ``offset``."""
    if offset == 0:
        return runs
    return tuple(type(iv)(iv.lo, iv.hi, iv.to_edge if iv.to_edge is None
                          else (iv.to_edge + offset) % m, iv.to_palm, iv.sliding_transfer,
                          iv.kind) for iv in runs)


#: The last part used and its batch arrays (which keep its partitions), as one tuple: read and
#: replaced whole, so that threads partitioning different parts never mix them up.
_LAST: tuple[Part, _Batch] | None = None


def _batch_of(part: Part) -> _Batch:
    """The batch arrays of ``part`` (kept, with its partitions, for the last part used)."""
    global _LAST
    last = _LAST
    if last is not None and last[0] is part:
        return last[1]
    b = _Batch(part)
    _LAST = (part, b)
    return b


def _multisection(brackets: list[tuple[int, float, float, Any, Any]], evaluate: Any, q: int,
                  flicker: float | None = None, budget: int = 0
                  ) -> list[tuple[int, float, Any, Any]]:
    """Where a piecewise-constant key changes inside ``brackets`` ``(owner, a, z, key at a, key
    at z)``, by batched multisection to LOCATE_TOL: ``[(owner, opening, key left, key right)]``
    in the order found. Each round evaluates ``evaluate(owners, openings)`` (a list of keys) at
    ``q`` evenly spaced inner points of every bracket and keeps the sub-brackets where the key
    changes. ``flicker``: several changes of one bracket within this width are one change, at
    their middle (a model's tolerances deciding right at a critical opening). ``budget``: a
    round shares this many points among its brackets when that gives each more than ``q`` (a
    round's cost is mostly fixed: a few brackets take fewer, finer rounds)."""
    out: list[tuple[int, float, Any, Any]] = []
    q0 = q
    while brackets:
        for br in brackets:
            if br[2] - br[1] <= LOCATE_TOL:
                out.append((br[0], 0.5 * (br[1] + br[2]), br[3], br[4]))
        brackets = [br for br in brackets if br[2] - br[1] > LOCATE_TOL]
        if not brackets:
            break
        q = max(q0, budget // len(brackets))
        t = (np.arange(1, q + 1) / (q + 1))[None, :]
        lo = np.array([br[1] for br in brackets])[:, None]
        hi = np.array([br[2] for br in brackets])[:, None]
        pts = (lo + t * (hi - lo)).ravel()
        ks = evaluate(np.repeat(np.array([br[0] for br in brackets], dtype=np.intp), q), pts)
        nxt: list[tuple[int, float, float, Any, Any]] = []
        for j, br in enumerate(brackets):
            seq_x = [br[1], *pts[j * q:(j + 1) * q].tolist(), br[2]]
            seq_k = [br[3], *ks[j * q:(j + 1) * q], br[4]]
            sub = [(br[0], seq_x[i], seq_x[i + 1], seq_k[i], seq_k[i + 1])
                   for i in range(q + 1) if seq_k[i] != seq_k[i + 1]]
            if flicker is not None and len(sub) > 1 and sub[-1][2] - sub[0][1] <= flicker:
                out.append((br[0], 0.5 * (sub[0][1] + sub[-1][2]), sub[0][3], sub[-1][4]))
                continue
            nxt += sub
        brackets = nxt
    return out


def _multisect(b: _Batch, codes: np.ndarray, brackets: list[tuple[int, float, float, Any, Any]],
               count: int, forbid: bool) -> list[list[tuple[float, Any, Any]]]:
    """Changes of the model's outcome inside ``brackets`` ``(j, a, z, key at a, key at z)`` of
    start node ``codes[j]``, by batched multisection to LOCATE_TOL (:func:`_multisection`):
    ``[(opening, key left, key right)]`` per j (unsorted)."""

    def evaluate(owners: np.ndarray, pts: np.ndarray) -> list:
        cp = codes[owners]
        return _keys(b, cp, *_batched(b, cp, pts, forbid))

    changes: list[list[tuple[float, Any, Any]]] = [[] for _ in range(count)]
    for j, x, left, right in _multisection(brackets, evaluate, MULTISECTION_POINTS):
        changes[j].append((x, left, right))
    return changes


def _partitions(part: Part, b: _Batch, nodes: list[tuple[int, str]], sliding: bool,
                lo_lim: float) -> list[tuple[Any, ...]]:
    from .tilt import _finish_runs

    forbid = not sliding
    codes = np.array([e + (0 if p == "left" else b.m) for e, p in nodes])
    width = math.pi - lo_lim
    xs = lo_lim + (np.arange(PARTITION_GRID) + 0.5) * (width / PARTITION_GRID)
    k = xs.size
    c_all = np.repeat(codes, k)
    keys = _keys(b, c_all, *_batched(b, c_all, np.tile(xs, codes.size), forbid))
    # brackets [node, a, b, key at a, key at b] of every change between neighbouring samples
    brackets = []
    first_key = []
    for j in range(codes.size):
        kj = keys[j * k:(j + 1) * k]
        first_key.append(kj[0])
        brackets += [(j, float(xs[i]), float(xs[i + 1]), kj[i], kj[i + 1])
                     for i in range(k - 1) if kj[i] != kj[i + 1]]
    changes = _multisect(b, codes, brackets, len(nodes), forbid)
    out = []
    cands = {p: closed_form_openings(part, p) for p in {p for _, p in nodes}}
    for j, (_, p) in enumerate(nodes):
        runs: list[list[Any]] = [[lo_lim, None, first_key[j]]]
        cf = cands[p]
        for c, _, key_right in sorted(changes[j], key=lambda x: x[0]):
            i = int(np.searchsorted(cf, c))
            near = [float(cf[n]) for n in (i - 1, i) if 0 <= n < cf.size
                    and abs(float(cf[n]) - c) <= SNAP_TOL]
            end = min(near, key=lambda x: abs(x - c)) if near else c
            runs[-1][1] = end
            runs.append([end, None, key_right])
        runs[-1][1] = math.pi
        out.append(_finish_runs([r for r in runs if r[1] > r[0]] or runs[-1:]))
    return out
