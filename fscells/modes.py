r"""Planar contact modes consistent with a planned motion (used to check a claim of Sec. 5).

The FS-cell paper says of the jamming example that beyond :math:`x = 3/4` "no contact mode other
than three rolling contacts is feasible", so the system must jam. We check this numerically for a
planar :class:`~fscells.system.ContactSystem`: each contact is rolling, sliding with the object's
relative velocity along :math:`+t` or :math:`-t`, or breaking (:math:`4^{n_c}` modes), and a mode
is **consistent** when both of these LPs (:func:`quasistatic.cone.solve_lp`) are feasible:

* kinematics, the position-controlled joints moving exactly as planned (effort-controlled joints
  free): (4) for the rolling rows and the sliding normals,
  :math:`\sigma_i (w_{it}^T\dot q - j_{it}\dot\theta) > 0` for a sliding contact with sign
  :math:`\sigma_i`, (5) for the breaking ones (strict inequalities by maximizing a common slack
  :math:`s \le 1` and requiring :math:`s >` :data:`MODE_TOL`);
* statics: a rolling force in its friction cone
  (:math:`a_i (n_i + \mu_i t_i) + b_i (n_i - \mu_i t_i)`, :math:`a_i, b_i \ge 0`), a sliding force
  on the edge opposing the motion (:math:`c_i (n_i - \sigma_i \mu_i t_i)`, :math:`c_i \ge 0`), no
  force at a breaking contact; the object's equilibrium (6) and the effort-controlled joints' rows
  of (7) hold (position-controlled joints supply whatever effort is needed).

With ``allow_stop=True`` the position-controlled joints may also stop (:math:`\dot\theta = 0`,
the jammed state) instead of following the plan.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from typing import Any

import numpy as np

from quasistatic.cone import solve_lp
from quasistatic.errors import InputError

from .system import ContactSystem

__all__ = ["MODE_TOL", "ModeCheck", "consistent_modes", "check_mode", "MODE_LABELS"]

#: Velocity slack (relative to the size of the planned motion's terms) above which a strict
#: kinematic inequality counts as satisfied; the LP solution is accurate to ~1e-8 relative.
MODE_TOL = 1e-7

#: Labels of the per-contact interactions enumerated.
MODE_LABELS = ("rolling", "sliding+", "sliding-", "breaking")


@dataclass(frozen=True)
class ModeCheck:
    """One contact mode (a label per contact) and whether it is kinematically and statically
    consistent with the (planned or stopped) motion."""

    mode: tuple[str, ...]
    kinematic: bool
    static: bool

    @property
    def consistent(self) -> bool:
        return self.kinematic and self.static

    def to_dict(self) -> dict[str, Any]:
        return {"mode": list(self.mode), "kinematic": self.kinematic, "static": self.static,
                "consistent": self.consistent}


def _kinematic(system: ContactSystem, mode: tuple[str, ...], planned: np.ndarray) -> bool:
    d, nj = system.dof, len(system.joints)
    effort = [k for k, j in enumerate(system.joints) if j.mode == "effort"]
    pos = [k for k in range(nj) if k not in effort]
    # variables: q_dot (free, d), theta_dot_I (free, len(effort)), s; free vars split +/-
    nfree = d + len(effort)
    eq_rows, eq_rhs, gt_rows, gt_rhs = [], [], [], []
    scale = 1e-300
    for i, m in enumerate(mode):
        for comp in ("n", "t"):
            w = system.W(comp)[:, i]
            j = system.J(comp)[i, :]
            row = np.concatenate([w, -j[effort]])
            rhs = float(j[pos] @ planned) if pos else 0.0
            scale = max(scale, float(np.abs(j[pos]) @ np.abs(planned)) if pos else 0.0)
            if m == "rolling" or (comp == "n" and m.startswith("sliding")):
                eq_rows.append(row)
                eq_rhs.append(rhs)
            elif comp == "t" and m.startswith("sliding"):
                sg = 1.0 if m == "sliding+" else -1.0
                gt_rows.append(sg * row)
                gt_rhs.append(sg * rhs)
            elif comp == "n" and m == "breaking":
                gt_rows.append(row)
                gt_rhs.append(rhs)
    scale = max(scale, 1.0)
    n = 2 * nfree + 1
    q = np.zeros(n)
    q[-1] = -1.0

    def split(rows: list[np.ndarray]) -> np.ndarray:
        R = np.array(rows).reshape(len(rows), nfree)
        return np.hstack([R, -R])

    A_eq = np.hstack([split(eq_rows), np.zeros((len(eq_rows), 1))]) if eq_rows else None
    b_eq = np.array(eq_rhs) if eq_rows else None
    # row z - rhs >= s  <=>  -row z + s <= -rhs ;  s <= scale
    ub = [np.hstack([-split(gt_rows), np.ones((len(gt_rows), 1))])] if gt_rows else []
    ub.append(np.concatenate([np.zeros(2 * nfree), [1.0]])[None, :])
    b_ub = np.concatenate([-np.array(gt_rhs) if gt_rows else np.zeros(0), [scale]])
    res = solve_lp(q, A_eq=A_eq, b_eq=b_eq, A_ub=np.vstack(ub), b_ub=b_ub)
    if res.status != "optimal" or res.x is None:
        return False
    return not gt_rows or float(res.x[-1]) > MODE_TOL * scale


def _static(system: ContactSystem, mode: tuple[str, ...]) -> bool:
    effort = [k for k, j in enumerate(system.joints) if j.mode == "effort"]
    cols_w, cols_j = [], []
    for i, (m, c) in enumerate(zip(mode, system.contacts, strict=True)):
        wn, wt = system.W("n")[:, i], system.W("t")[:, i]
        jn, jt = system.J("n")[i, :], system.J("t")[i, :]
        if m == "rolling":
            for sg in (1.0, -1.0):
                cols_w.append(wn + sg * c.mu * wt)
                cols_j.append(jn + sg * c.mu * jt)
        elif m.startswith("sliding"):
            sg = 1.0 if m == "sliding+" else -1.0
            cols_w.append(wn - sg * c.mu * wt)
            cols_j.append(jn - sg * c.mu * jt)
    g = -np.asarray(system.g_obj)
    if not cols_w:
        return bool(np.allclose(g, 0.0))
    W = np.column_stack(cols_w)
    J = np.array(cols_j).reshape(len(cols_j), len(system.joints))
    A = np.vstack([W, J[:, effort].T]) if effort else W
    tau_I = np.array([system.joints[k].effort for k in effort], dtype=float)
    b = np.concatenate([g, tau_I - np.asarray(system.g_man)[effort]]) if effort else g
    res = solve_lp(np.zeros(A.shape[1]), A_eq=A, b_eq=b)
    return res.status == "optimal"


def check_mode(system: ContactSystem, mode: tuple[str, ...], allow_stop: bool = False
               ) -> ModeCheck:
    """Consistency of one planar mode (labels from :data:`MODE_LABELS`, one per contact)."""
    if system.dimension != 2:
        raise InputError("system.dimension", system.dimension, "2 (planar modes only)")
    if len(mode) != len(system.contacts) or any(m not in MODE_LABELS for m in mode):
        raise InputError("mode", mode, f"{len(system.contacts)} labels from {MODE_LABELS}")
    if any(m == "rolling" and c.mu == 0.0 for m, c in zip(mode, system.contacts, strict=True)):
        return ModeCheck(tuple(mode), False, False)
    planned = system.planned_velocities
    kin = _kinematic(system, tuple(mode), planned)
    if not kin and allow_stop:
        kin = _kinematic(system, tuple(mode), np.zeros_like(planned))
    return ModeCheck(tuple(mode), kin, _static(system, tuple(mode)))


def consistent_modes(system: ContactSystem, allow_stop: bool = False) -> tuple[ModeCheck, ...]:
    """Every planar mode that is kinematically and statically consistent (see the module doc)."""
    out = []
    for mode in itertools.product(MODE_LABELS, repeat=len(system.contacts)):
        mc = check_mode(system, mode, allow_stop)
        if mc.consistent:
            out.append(mc)
    return tuple(out)
