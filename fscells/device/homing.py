r"""Squeeze annotations and jam-aware search of sensorless homing sequences.

A homing sequence (:func:`quasistatic.palms.homing.home`) moves the cone by fixed-theta squeezes
along the baseline of the palm P that is horizontal, each followed by a tilt from P. The part may
be in any state of the set before the squeeze (the start set at the flat pose, else the set the
previous tilt left). Which of them does the squeeze press against the rising palm Q?

* A state resting on a stable edge J of P: the squeeze configuration of ``(J, P)`` at every
  opening of the squeeze (the baseline lies in J's region, Thm. 6, so the model never tips it).
* A state on Q (every state of the other palm at the flat pose; without sliding transfers, a part
  a tilt left pressed into the hinge): the model carries it
  (:func:`quasistatic.palms.simulate.execute` along the squeeze). If it ends on a stable edge J
  of P (at the flat pose it slides across the hinge onto J as soon as Q rises; without sliding
  transfers it may tip over the hinge vertex onto P), it is annotated as ``(J, P)`` over the
  *whole* squeeze: its actual squeeze is the part after it arrived, so the verdict is
  conservative. Otherwise it stays on Q with a vertex at the hinge: no squeeze between the palms
  (the part at the hinge, one degenerate configuration with null verdicts).

The step's annotation (:class:`~fscells.device.annotate.SqueezeWalk`, the ``"jamming"`` object of
``fscells plan``) is the worst over the states: ``first_order_stable`` False if any squeezed state
is not first-order stable, ``jamming_possible`` True if any may jam, the smallest ``mu_jam``, and
``configurations`` the number of configurations summed over the states (each held state counts
one). The same states are passed to the homing search's squeeze predicate
(``accept_squeeze`` of :func:`quasistatic.palms.homing.home`) by :func:`jam_aware_home`.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

from quasistatic.errors import InputError
from quasistatic.palms.graph import Node
from quasistatic.palms.homing import (
    MAX_SETS,
    HomingSequence,
    OutcomeTables,
    home,
    outcome_tables,
)
from quasistatic.palms.plan import VALIDATION_STEP
from quasistatic.part import Part, require_part

from .annotate import (
    NOT_A_SQUEEZE,
    BaselineShape,
    SqueezeWalk,
    baseline_shape,
    squeeze_predicate,
    squeeze_walk,
)
from .squeeze import check_mu

__all__ = ["homing_squeezed_states", "annotate_homing", "JamAwareHoming", "jam_aware_home"]


def homing_squeezed_states(part: Part, sequence: HomingSequence
                           ) -> tuple[tuple[Node | None, ...], ...]:
    """Per step of ``sequence``, the states its squeeze presses against the rising palm.

    One tuple per state the part may be in before the step (``sequence.starts`` for the first
    motion, else the set after the previous tilt): the squeezed state on the horizontal palm, or
    None when the state stays on the other palm at the hinge (not squeezed). Steps that are not
    squeezes get an empty tuple.
    """
    from quasistatic.palms.simulate import execute

    if not isinstance(sequence, HomingSequence):
        raise InputError("sequence", type(sequence).__name__, "a quasistatic HomingSequence")
    out: list[tuple[Node | None, ...]] = []
    k = 0
    stable = set(part.stable_edges)
    for step in sequence.steps:
        if step.motion != "squeeze":
            out.append(())
            k += step.motion == "tilt"
            continue
        palm = sequence.motions[k].palm
        before = sequence.starts if k == 0 else sequence.state_sets[k - 1]
        got: list[Node | None] = []
        for st in before:
            if st.palm == palm and st.edge in stable:
                got.append(st)
                continue
            res = execute(part, st.edge, st.palm, controls=[step.start, step.end],
                          sliding_transfer=sequence.sliding_transfer, step=VALIDATION_STEP)
            f = res.final
            got.append(Node(int(f[0]), palm) if f is not None and f[1] == palm
                       and int(f[0]) in stable else None)
        out.append(tuple(got))
    return tuple(out)


def _worst(walks: list[SqueezeWalk], closing: bool, held: int) -> SqueezeWalk:
    fs = [w.first_order_stable for w in walks if w.first_order_stable is not None]
    jam = [w.jamming_possible for w in walks if w.jamming_possible is not None]
    mj = [w.mu_jam for w in walks if w.mu_jam is not None]
    if not closing and not jam:
        jam = [False]  # an opening squeeze cannot jam, even with every state held
    return SqueezeWalk(closing, (all(fs) if fs else None), (any(jam) if jam else None),
                       (min(mj) if mj else None),
                       sum(w.configurations for w in walks) + held)


def annotate_homing(part: Part, sequence: HomingSequence, mu: Any
                    ) -> tuple[SqueezeWalk, ...]:
    """The annotation of every step of ``sequence`` at friction ``mu`` (module docstring): for a
    squeeze, :func:`~fscells.device.annotate.squeeze_walk` of every squeezed state, the worst;
    a tilt gets null verdicts.

    >>> from quasistatic import builtin_part, home
    >>> rect = builtin_part("rectangle-3x2")
    >>> h = home(rect)
    >>> [(w.closing, w.jamming_possible, w.configurations) for w in annotate_homing(rect, h, 0.5)]
    [(True, True, 8), (False, None, 0)]
    """
    f = check_mu(mu)
    squeezed = homing_squeezed_states(part, sequence)
    shapes: dict[Node, BaselineShape] = {}
    out = []
    for step, states in zip(sequence.steps, squeezed, strict=True):
        if step.motion != "squeeze":
            out.append(NOT_A_SQUEEZE)
            continue
        walks = []
        for n in dict.fromkeys(s for s in states if s is not None):
            if n not in shapes:
                shapes[n] = baseline_shape(part, n.edge, n.palm)
            walks.append(squeeze_walk(part, n.edge, n.palm, step.start[0], step.end[0], f,
                                      shapes[n]))
        held = sum(s is None for s in states)
        out.append(_worst(walks, step.end[0] < step.start[0], held))
    return tuple(out)


@dataclass(frozen=True)
class JamAwareHoming:
    """A validated homing sequence whose closing squeezes cannot jam at ``mu`` (``to_dict``: the
    ``quasistatic home`` JSON, each step with its ``"jamming"`` annotation)."""

    homing: HomingSequence
    mu: float
    jamming: tuple[SqueezeWalk, ...]

    @property
    def found(self) -> bool:
        return self.homing.found

    def to_dict(self) -> dict[str, Any]:
        doc = self.homing.to_dict()
        for step, w in zip(doc["steps"], self.jamming, strict=True):
            step["jamming"] = w.to_dict()
        return doc


def jam_aware_home(part: Part, goal: Any = None, *, mu: Any, sliding_transfer: bool = True,
                   min_opening: Any = 0.0, starts: Any = None,
                   tables: OutcomeTables | None = None,
                   max_sets: Any = MAX_SETS) -> JamAwareHoming:
    """:func:`quasistatic.palms.homing.home` with friction ``mu`` (its friction-augmented
    outcomes) and the squeeze predicate of ``mu`` (:func:`~fscells.device.annotate.
    squeeze_predicate`: no closing squeeze of a squeezed state may jam); every step of the result
    is annotated (:func:`annotate_homing`). When no sequence avoids jamming but the plain search
    finds one, the result is ``found: false`` and the reason says so.

    >>> from quasistatic import builtin_part
    >>> h = jam_aware_home(builtin_part("rectangle-3x2"), mu=0.5)
    >>> h.found, [round(m.opening, 4) for m in h.homing.motions]
    (True, [2.3562])
    """
    f = check_mu(mu)
    require_part(part)
    if tables is None:
        tables = outcome_tables(part, sliding_transfer=sliding_transfer,
                                min_opening=min_opening)
    opts: dict[str, Any] = dict(mu=f, sliding_transfer=sliding_transfer,
                                min_opening=min_opening, starts=starts, tables=tables,
                                max_sets=max_sets)
    h = home(part, goal, accept_squeeze=squeeze_predicate(part, f), **opts)
    if not h.found and h.motion_set_size:
        plain = home(part, goal, **opts)
        if plain.found:
            walks = annotate_homing(part, plain, f)
            bad = sum(w.jamming_possible is True for w in walks)
            h = replace(h, reason=f"every homing sequence found needs a closing squeeze that "
                        f"may jam at mu = {f:g} (the plain sequence has {bad} such "
                        f"squeeze(s)); {h.reason}")
    return JamAwareHoming(h, f, annotate_homing(part, h, f))
