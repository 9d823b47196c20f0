"""Homing sequences with squeeze annotations and the jam-aware homing search (fscells.device).

Known answers: a step's annotation is the worst of the squeeze walks of its squeezed states,
computed directly; at the flat pose with sliding transfers every state of the rising palm slides
onto the same edge of the horizontal palm (``notes/homing.md``); the rectangle's long-edge corner
squeeze has mu_jam = tan(phi / 2), so its one-tilt homing at opening pi/4 may jam at mu = 0.5 and
the jam-aware search moves the tilt above pi/2 (the part at the hinge, no squeeze); mirroring the
part swaps the palms and keeps every verdict; at mu = 0 nothing can jam.
"""

from __future__ import annotations

import json
import math

import pytest

from fscells.cli import main
from fscells.device import (
    annotate_homing,
    homing_squeezed_states,
    jam_aware_home,
    squeeze_walk,
)
from quasistatic import InputError, Part, builtin_part
from quasistatic.palms.homing import home
from quasistatic.palms.simulate import execute

JAMMING_KEYS = {"closing", "first_order_stable", "jamming_possible", "mu_jam", "configurations"}
HOME_KEYS = {"found", "starts", "final", "motions", "steps", "state_sets", "symmetry", "expanded",
             "reason", "parameters"}

#: Two routes of the same lambdified expressions (mirrored coordinates): round-off only.
MIRROR_TOL = 1e-12


def quad() -> Part:
    """The asymmetric quadrilateral of notes/homing.md (hand-derived three-tilt sequence)."""
    return Part.create([[0, 0], [3, 0], [2, 2], [0, 1]], name="quad")


def _by_hand(part, h, mu):
    """The step annotations recomputed from the squeezed states with squeeze_walk directly."""
    out = []
    for step, states in zip(h.steps, homing_squeezed_states(part, h), strict=True):
        if step.motion != "squeeze":
            out.append((False, None, None, None, 0))
            continue
        walks = [squeeze_walk(part, n.edge, n.palm, step.start[0], step.end[0], mu)
                 for n in dict.fromkeys(s for s in states if s is not None)]
        fs = [w.first_order_stable for w in walks if w.first_order_stable is not None]
        jam = [w.jamming_possible for w in walks if w.jamming_possible is not None]
        mj = [w.mu_jam for w in walks if w.mu_jam is not None]
        closing = step.end[0] < step.start[0]
        out.append((closing, all(fs) if fs else None,
                    any(jam) if jam else (None if closing else False), min(mj) if mj else None,
                    sum(w.configurations for w in walks) + sum(s is None for s in states)))
    return out


def _tuples(walks):
    return [(w.closing, w.first_order_stable, w.jamming_possible, w.mu_jam, w.configurations)
            for w in walks]


@pytest.mark.parametrize("sliding", [True, False])
def test_step_annotation_is_the_worst_walk_of_its_squeezed_states(sliding):
    part, mu = quad(), 0.3
    h = home(part, mu=mu, sliding_transfer=sliding)
    assert h.found
    got = annotate_homing(part, h, mu)
    assert _tuples(got) == _by_hand(part, h, mu)
    squeezed = homing_squeezed_states(part, h)
    first = h.motions[0].palm
    if sliding:  # flat pose: every state ends on the same edge of the horizontal palm
        assert list(squeezed[0]) == [type(s)(s.edge, first) for s in h.starts]
    k = 0
    for step, states, w in zip(h.steps, squeezed, got, strict=True):
        if step.motion == "tilt":
            assert (w.first_order_stable, w.jamming_possible, w.mu_jam, w.configurations) == (
                None, None, None, 0) and states == ()
            k += 1
        else:  # squeezed states rest on the palm the next tilt starts from
            before = h.starts if k == 0 else h.state_sets[k - 1]
            assert len(states) == len(before)
            assert all(s is None or s.palm == h.motions[k].palm for s in states)


def test_rectangle_corner_squeeze_and_jam_aware_tilt_above_pi_over_2():
    rect = builtin_part("rectangle-3x2")
    h = home(rect, mu=0.5)
    assert [round(m.opening, 12) for m in h.motions] == [round(math.pi / 4, 12)]
    (w, tilt) = annotate_homing(rect, h, 0.5)
    assert w.closing and w.jamming_possible is True and tilt.configurations == 0
    # every state slides onto the right palm; each edge: at the hinge down to pi/2, then a corner
    assert w.configurations == 8
    long_edge = squeeze_walk(rect, 0, "right", math.pi, math.pi / 4, 0.5)
    assert long_edge.mu_jam == pytest.approx(math.tan(math.pi / 8), abs=1e-12)
    assert w.mu_jam == min(squeeze_walk(rect, e, "right", math.pi, math.pi / 4, 0.5).mu_jam
                           for e in range(4))
    j = jam_aware_home(rect, mu=0.5)
    assert j.found and [m.opening for m in j.homing.motions] == [pytest.approx(3 * math.pi / 4)]
    assert j.jamming[0].jamming_possible is None and j.jamming[0].configurations == 4
    assert [str(n) for n in j.homing.final] == ["0:left", "2:left"]


def test_mirroring_swaps_palms_and_keeps_every_verdict():
    part = quad()
    mir = part.mirrored()  # vertex k -> n-1-k keeps the edge numbering here (hand-checked)
    for sliding in (True, False):
        a, b = home(part, mu=0.3, sliding_transfer=sliding), home(mir, mu=0.3,
                                                                   sliding_transfer=sliding)
        assert [(m.palm, m.opening) for m in b.motions] == [
            ("left" if m.palm == "right" else "right", pytest.approx(m.opening, abs=1e-9))
            for m in a.motions]
        wa, wb = annotate_homing(part, a, 0.3), annotate_homing(mir, b, 0.3)
        for x, y in zip(wa, wb, strict=True):
            assert (x.closing, x.first_order_stable, x.jamming_possible, x.configurations) == (
                y.closing, y.first_order_stable, y.jamming_possible, y.configurations)
            assert (x.mu_jam is None) == (y.mu_jam is None)
            if x.mu_jam is not None:
                assert x.mu_jam == pytest.approx(y.mu_jam, abs=MIRROR_TOL)


def test_jam_aware_homing_at_high_mu_has_no_jamming_squeeze():
    part, mu = quad(), 1.0
    plain = home(part, mu=mu)
    assert any(w.jamming_possible is True for w in annotate_homing(part, plain, mu))
    j = jam_aware_home(part, mu=mu)
    assert j.found and len(j.homing.motions) > len(plain.motions)
    assert all(w.jamming_possible is not True for w in j.jamming)
    assert _tuples(j.jamming) == _by_hand(part, j.homing, mu)
    final = set(j.homing.final)
    for s in j.homing.starts:  # executed again in the model, independently of the search
        res = execute(part, s.edge, s.palm, list(j.homing.controls), step=0.02)
        assert (res.final[0], res.final[1]) in {(n.edge, n.palm) for n in final}


def test_no_jam_free_homing_is_found_false_with_the_reason():
    j = jam_aware_home(quad(), mu=1.0, sliding_transfer=False)
    assert not j.found and j.jamming == ()
    assert "may jam at mu = 1" in j.homing.reason and "squeeze predicate" in j.homing.reason


def test_mu_zero_nothing_jams_and_the_search_is_the_plain_one():
    for part in (builtin_part("rectangle-3x2"), quad()):
        plain = home(part, mu=0.0)
        j = jam_aware_home(part, mu=0.0)
        assert j.homing.motions == plain.motions
        assert all(w.jamming_possible is not True for w in j.jamming)
        # without friction c_touch = 0: a squeeze that pushes is never first-order stable
        assert all(w.first_order_stable is not True for w in j.jamming)


def test_bad_input():
    rect = builtin_part("rectangle-3x2")
    h = home(rect)
    with pytest.raises(InputError, match="mu"):
        annotate_homing(rect, h, -0.1)
    with pytest.raises(InputError, match="sequence"):
        annotate_homing(rect, "0:left", 0.5)
    with pytest.raises(InputError, match="accept_squeeze"):
        home(rect, accept_squeeze=3)
    with pytest.raises(InputError, match="mu"):
        jam_aware_home(rect, mu=float("nan"))


def test_cli_json_has_the_keys_of_quasistatic_home_and_jamming(capsys):
    from quasistatic.cli import main as qs_main

    assert main(["home", "rectangle-3x2", "--mu", "0.5", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert qs_main(["home", "rectangle-3x2", "--mu", "0.5", "--json"]) == 0
    ref = json.loads(capsys.readouterr().out)
    assert set(doc) == set(ref) == HOME_KEYS
    assert [set(s) - {"jamming"} for s in doc["steps"]] == [set(s) for s in ref["steps"]]
    for s in doc["steps"]:
        assert set(s["jamming"]) == JAMMING_KEYS
    assert doc["steps"][0]["jamming"]["closing"] is True
    assert main(["home", "rectangle-3x2", "--mu", "0.5"]) == 0
    assert "squeezes at mu = 0.5" in capsys.readouterr().out
