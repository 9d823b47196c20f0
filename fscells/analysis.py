r"""The whole FS-cell verdict of a contact system: :func:`analyze` -> :class:`FSCellReport`.

Theorem 3 of the FS-cell paper (Theorem 1 when every :math:`\mu_i = 0`): the contact mode is
first-order stable when

0. the configuration is in the contact-formation cell (eq. (1): no ``geometry_violations``);
1. Cor. 1/3: :math:`\text{dof} \le m \le \text{dof} + n_\theta` (:math:`m = 3n_R + n_S`;
   planar :math:`2 n_R + n_S`, dof 3);
2. ``rank_ok``: (23) :math:`\text{rank}\,W_A = \text{dof}`, (24) :math:`P_I` nonsingular,
   (30) :math:`\text{rank}\,W_{A\mu} = \text{dof}`, (31) :math:`Q_I` nonsingular, with
   :math:`E_P = E_Q` = the system's effort-controlled joints (exactly :math:`m - \text{dof}` of
   them; the other joints position-controlled);
3. the planned motion is consistent with the mode: breaking contacts separate (5), every
   frictional sliding contact slides (and in its given direction, if one is given);
4. ``forces_ok``: (25) rolling forces strictly inside their cones, (26) :math:`c_{in} > 0`;
5. ``jamming_possible`` is False: (39)-(40) infeasible (Theorem 2's LP, :mod:`fscells.jamming`).

Values that are undefined (a singular :math:`Q_I`) are ``None`` and the reasons say why.
``passive``: the mode needs no effort-controlled joint (:math:`m = \text{dof}`; Sec. 4.1).

>>> from fscells.example import block_finger_system
>>> r = analyze(block_finger_system(x=0.5))
>>> r.first_order_stable, r.passive, [round(c, 4) for c in r.contact_forces]
(True, True, [1.75, 1.25, 2.2361])
>>> analyze(block_finger_system(x=1.0)).jamming_possible
True
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from quasistatic.errors import InputError

from .fscell import (
    applicable_forces,
    contact_count_ok,
    force_conditions,
    force_labels,
    force_tolerance,
    friction_matrices,
)
from .jamming import corollary2_no_jam, jammed_joints, jamming_lp, jamming_matrix
from .kinematics import (
    SPEED_TOL,
    admissible_selections,
    breaking_matrices,
    constraint_matrices,
    is_nonsingular,
    matrix_rank,
    p_matrix,
    sliding_directions,
    solve_velocities,
)
from .system import ContactSystem, Joint

__all__ = ["FSCellReport", "analyze", "format_report"]


def _names(system: ContactSystem, idx: Any) -> list[str]:
    return [system.joints[k].name for k in idx]


@dataclass(frozen=True)
class FSCellReport:
    """The FS-cell verdict of one contact system (``to_dict`` is the CLI's JSON report)."""

    dimension: int
    contacts: tuple[str, ...]
    interactions: tuple[str, ...]
    joints: tuple[str, ...]
    effort_joints: tuple[str, ...]
    constraint_count: int
    count_ok: bool
    rank_W_A: int
    rank_W_Amu: int | None
    rank_ok: bool
    admissible_effort_joints: tuple[tuple[str, ...], ...]
    object_velocity: tuple[float, ...] | None
    sliding_directions: tuple[dict[str, Any], ...]
    contact_force_labels: tuple[str, ...]
    contact_forces: tuple[float, ...] | None
    forces_ok: bool
    position_efforts: dict[str, float] | None
    jammed_joints: tuple[str, ...]
    jamming_matrix: tuple[tuple[float, ...], ...] | None
    jamming_possible: bool | None
    jamming_margin: float | None
    jamming_witness: dict[str, list[float]] | None
    corollary2_no_jam: bool | None
    first_order_stable: bool
    passive: bool
    frictionless: bool
    geometry_ok: bool
    theorem: str
    reasons: tuple[str, ...]

    def to_dict(self) -> dict[str, Any]:
        return {
            "dimension": self.dimension,
            "contacts": list(self.contacts),
            "interactions": list(self.interactions),
            "joints": list(self.joints),
            "effort_joints": list(self.effort_joints),
            "constraint_count": self.constraint_count,
            "count_ok": self.count_ok,
            "rank_W_A": self.rank_W_A,
            "rank_W_Amu": self.rank_W_Amu,
            "rank_ok": self.rank_ok,
            "admissible_effort_joints": [list(s) for s in self.admissible_effort_joints],
            "object_velocity": None if self.object_velocity is None else list(self.object_velocity),
            "sliding_directions": [dict(s) for s in self.sliding_directions],
            "contact_force_labels": list(self.contact_force_labels),
            "contact_forces": None if self.contact_forces is None else list(self.contact_forces),
            "forces_ok": self.forces_ok,
            "position_efforts": self.position_efforts,
            "jammed_joints": list(self.jammed_joints),
            "jamming_matrix": None if self.jamming_matrix is None
            else [list(r) for r in self.jamming_matrix],
            "jamming_possible": self.jamming_possible,
            "jamming_margin": self.jamming_margin,
            "jamming_witness": self.jamming_witness,
            "corollary2_no_jam": self.corollary2_no_jam,
            "first_order_stable": self.first_order_stable,
            "passive": self.passive,
            "frictionless": self.frictionless,
            "geometry_ok": self.geometry_ok,
            "theorem": self.theorem,
            "reasons": list(self.reasons),
        }


def analyze(system: ContactSystem) -> FSCellReport:
    """Evaluate Theorem 3 (Theorem 1 if frictionless) for ``system`` (see the module docstring).

    Only the direction of the planned joint velocities matters (eq. (4)-(5) are linear in them):
    they are scaled so that the largest magnitude is 1 before the analysis, and
    ``object_velocity`` and the sliding velocities are reported for the scaled plan.
    """
    if not isinstance(system, ContactSystem):
        raise InputError("system", type(system).__name__, "a fscells ContactSystem")
    system = _unit_planned_velocities(system)
    d = system.dof
    nj = len(system.joints)
    W, J = constraint_matrices(system)
    m = W.shape[1]
    effort = tuple(k for k, j in enumerate(system.joints) if j.mode == "effort")
    reasons: list[str] = [f"(1) outside the contact-formation cell: {v}"
                          for v in system.geometry_violations]

    # --- Cor. 1/3 and the kinematic conditions (23)-(24)
    count_ok = contact_count_ok(system)
    if not count_ok:
        reasons.append(f"Cor. 1/3: {m} contact constraints, expected {d} <= m <= {d + nj}")
    rank_A = matrix_rank(W)
    if rank_A < d:
        reasons.append(f"(23) rank W_A = {rank_A} < {d}: the object velocity is not unique")
    selections = admissible_selections(W, J)
    square = len(effort) == m - d
    p_ok = square and is_nonsingular(p_matrix(W, J, effort))
    if not square:
        have = ", ".join(system.effort_joints) or "none"
        if m < d:
            reasons.append(f"(24) undefined: {m} contact constraints cannot fix the object's {d} "
                           "degrees of freedom, whatever the effort-controlled joints")
        else:
            reasons.append(f"(24) the contact mode needs exactly {m - d} effort-controlled "
                           f"joint(s); the system has {len(effort)} ({have})")
    elif not p_ok:
        reasons.append(f"(24) P_I singular for effort joints {list(system.effort_joints)}")
    if not p_ok and selections:
        reasons.append("admissible effort-joint selections: "
                       + "; ".join(str(_names(system, s)) if s else "none (no effort joint)"
                                   for s in selections))

    # --- velocities, (5), sliding directions (27)-(28)
    vel = solve_velocities(system) if square else None
    q_dot = None
    if vel is not None and vel.unique:
        q_dot = tuple(float(v) + 0.0 for v in vel.q_dot)  # type: ignore[union-attr]
        WB, JB, bidx = breaking_matrices(system)
        sep = WB.T @ vel.q_dot - JB @ vel.theta_dot
        terms = np.abs(WB.T @ vel.q_dot) + np.abs(JB @ vel.theta_dot)
        for k, i in enumerate(bidx):
            if not sep[k] > SPEED_TOL * max(float(terms[k]), np.finfo(float).tiny):
                reasons.append(f"(5) breaking contact {system.contacts[i].name}: separation "
                               f"velocity {sep[k]:.6g} is not > 0 under the planned motion")
    dirs = sliding_directions(system, vel) if vel is not None else sliding_directions(
        system, _no_velocity())
    for s in dirs:
        c = system.contacts[system.contact_index(s.contact)]
        if c.mu == 0.0:
            continue
        if s.source == "undetermined" and s.velocity is not None:
            reasons.append(f"(27)-(28) contact {s.contact} does not slide under the planned "
                           "motion (zero sliding velocity)")
        elif s.source == "undetermined":
            reasons.append(f"(27)-(28) sliding direction of contact {s.contact} undetermined "
                           "(no unique velocities and none given)")
        elif not s.consistent:
            reasons.append(f"(27)-(28) the given sliding direction of contact {s.contact} "
                           f"disagrees with the planned motion (sliding velocity {s.velocity})")

    # --- frictional matrices, (30)-(31), (29), (25)-(26)
    fm = friction_matrices(system, dirs)
    rank_mu = None
    q_ok = False
    c_A = tau_II = None
    if fm is not None:
        rank_mu = matrix_rank(fm.W_Amu)
        if rank_mu < d:
            reasons.append(f"(30) rank W_Amu = {rank_mu} < {d}")
        if square:
            c_A, tau_II = applicable_forces(system, fm, effort)
            if c_A is not None:  # + 0.0: no negative zeros in reports (mu = 0: c_finger = -0)
                c_A = np.asarray(c_A, dtype=float) + 0.0
                # a component within the force tolerance is a round-off zero: report it as 0
                c_A[np.abs(c_A) <= force_tolerance(system, effort)] = 0.0
            q_ok = c_A is not None
            if not q_ok:
                reasons.append(f"(31) Q_I singular for effort joints {list(system.effort_joints)}"
                               ": the contact forces are not unique")
    rank_ok = bool(rank_A == d and p_ok and rank_mu == d and q_ok)
    forces_ok = False
    if c_A is not None:
        freasons = force_conditions(system, c_A, effort)
        forces_ok = not freasons
        reasons.extend(freasons)
    elif fm is not None and square and q_ok is False:
        pass  # already explained by (31)
    pos = [k for k in range(nj) if k not in effort]
    efforts = None if tau_II is None else {
        system.joints[k].name: float(v) for k, v in zip(pos, tau_II, strict=True)}

    # --- jamming (32)-(40)
    frictional_sliding = any(c.interaction == "sliding" and c.mu > 0 for c in system.contacts)
    jam_names: tuple[str, ...] = ()
    M = None
    jam_possible: bool | None = None
    margin = None
    witness = None
    cor2 = None
    if fm is not None and square and q_ok:
        jam = jammed_joints(system, fm, effort)
        jam_names = tuple(_names(system, jam.indices))
        M = jamming_matrix(system, fm, effort, jam)
    if not frictional_sliding:
        jam_possible = False  # no sliding contact can convert to rolling (mu = 0 or none)
    elif M is not None:
        n_free = fm.W_y.shape[1]  # type: ignore[union-attr]
        test = jamming_lp(M, n_free)
        jam_possible = test.feasible
        margin = test.margin if np.isfinite(test.margin) else None
        if test.feasible:
            witness = {"c_y": test.c_y.tolist(), "c_z": test.c_z.tolist()}  # type: ignore
            if M.shape[0] == 0:
                reasons.append("(32)-(36) converting the sliding contacts to rolling alters no "
                               "position-controlled joint: nothing prevents the conversion")
            else:
                reasons.append(f"(39)-(40) feasible: jamming possible (slack {test.margin:.3g})")
    else:
        reasons.append("(39) jamming matrix undefined (Q_I singular or the forces undetermined)")
    if system.dimension == 2 and M is not None:
        cor2 = corollary2_no_jam(M)

    stable = bool(count_ok and rank_ok and forces_ok and jam_possible is False and not any(
        r.startswith(("(1)", "(5)", "(27)")) for r in reasons))
    if stable:
        reasons = []
    return FSCellReport(
        dimension=system.dimension,
        contacts=system.contact_names,
        interactions=tuple(c.interaction for c in system.contacts),
        joints=system.joint_names,
        effort_joints=system.effort_joints,
        constraint_count=m,
        count_ok=count_ok,
        rank_W_A=rank_A,
        rank_W_Amu=rank_mu,
        rank_ok=rank_ok,
        admissible_effort_joints=tuple(tuple(_names(system, s)) for s in selections),
        object_velocity=q_dot,
        sliding_directions=tuple(s.to_dict() for s in dirs),
        contact_force_labels=force_labels(system),
        contact_forces=None if c_A is None else tuple(float(v) for v in c_A),
        forces_ok=forces_ok,
        position_efforts=efforts,
        jammed_joints=jam_names,
        jamming_matrix=None if M is None else tuple(tuple(float(v) for v in r) for r in M),
        jamming_possible=jam_possible,
        jamming_margin=margin,
        jamming_witness=witness,
        corollary2_no_jam=cor2,
        first_order_stable=stable,
        passive=m == d,
        frictionless=system.frictionless,
        geometry_ok=not system.geometry_violations,
        theorem="1" if system.frictionless else "3",
        reasons=tuple(reasons),
    )


def _fmt(v: float) -> str:
    return f"{v:.6g}"


def _cell_class(report: FSCellReport) -> str:
    """Passive (m = dof), active (m > dof: effort-controlled joints needed), or neither."""
    m, d = report.constraint_count, 3 if report.dimension == 2 else 6
    if m == d:
        return "passive (no effort-controlled joint needed)"
    if m > d:
        return f"active (needs {m - d} effort-controlled joint(s))"
    return f"none ({m} contact constraints < {d} object degrees of freedom)"


def format_report(report: FSCellReport) -> str:
    """A readable multi-line text of ``report`` (the CLI's default output)."""
    yes = {True: "yes", False: "no", None: "undetermined"}
    kind = "planar" if report.dimension == 2 else "spatial"
    law = "frictionless, Theorem 1" if report.frictionless else "Coulomb friction, Theorem 3"
    lines = [f"FS-cell report ({kind}, {law})"]
    lines.append("contacts:      " + ", ".join(
        f"{n} ({i})" for n, i in zip(report.contacts, report.interactions, strict=True)))
    lines.append("joints:        " + (", ".join(report.joints) or "none")
                 + "; effort-controlled: " + (", ".join(report.effort_joints) or "none"))
    lines.append(f"constraints:   m = {report.constraint_count}, rank W_A = {report.rank_W_A}, "
                 f"rank W_Amu = {report.rank_W_Amu if report.rank_W_Amu is not None else '-'}"
                 f"  -> rank conditions (23)-(24), (30)-(31): {yes[report.rank_ok]}")
    lines.append("cell class:    " + _cell_class(report))
    if report.contact_forces is None:
        lines.append("contact forces c_A: undetermined")
    else:
        lines.append("contact forces c_A:")
        for lab, v in zip(report.contact_force_labels, report.contact_forces, strict=True):
            lines.append(f"  {lab:<24} {_fmt(v)}")
    lines.append(f"forces ok (25)-(26): {yes[report.forces_ok]}")
    if report.position_efforts:
        lines.append("position-joint efforts tau_II: " + ", ".join(
            f"{k} = {_fmt(v)}" for k, v in report.position_efforts.items()))
    if report.jamming_matrix is None:
        lines.append("jamming matrix (39): undefined")
    else:
        lines.append("jamming matrix (39) (rows: " + (", ".join(report.jammed_joints) or "none")
                     + "):")
        for row in report.jamming_matrix:
            lines.append("  [" + ", ".join(_fmt(v) for v in row) + "]")
    lines.append(f"jamming possible (Thm. 2 LP): {yes[report.jamming_possible]}"
                 + ("" if report.corollary2_no_jam is None else
                    f"; Cor. 2 rules jamming out: {yes[report.corollary2_no_jam]}"))
    lines.append(f"first-order stable: {'YES' if report.first_order_stable else 'NO'}")
    for r in report.reasons:
        lines.append(f"  - {r}")
    return "\n".join(lines) + "\n"


def _unit_planned_velocities(system: ContactSystem) -> ContactSystem:
    """``system`` with its planned joint velocities divided by the largest magnitude among them."""
    # a position joint always has its planned velocity (Joint checks it)
    planned = [(j.name, j.velocity) for j in system.joints
               if j.mode == "position" and j.velocity is not None]
    top = max((abs(v) for _, v in planned), default=0.0)
    if top in (0.0, 1.0):
        return system
    return system.with_joints({name: Joint(name, "position", velocity=v / top)
                               for name, v in planned})


def _no_velocity():
    from .kinematics import VelocitySolution

    return VelocitySolution(False, None, None)
