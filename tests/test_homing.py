"""Sensorless homing (thesis Ch. 5, Thm. 16, Sec. 8.1.1): known answers, validation, friction.

Hand derivations: ``notes/homing.md``. Every returned sequence is re-executed here with the
executor (independently of the search) from every start state.
"""

from __future__ import annotations

import functools
import json
import math
import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from quasistatic import InputError, Part
from quasistatic.cli import main
from quasistatic.palms.graph import Node
from quasistatic.palms.homing import (
    FLAT_POSE,
    home,
    outcome_tables,
    power_set_graph,
    rotation_symmetry,
    state_orbits,
    state_sets,
)
from quasistatic.palms.manipulator import baseline_tilt
from quasistatic.palms.simulate import execute
from quasistatic.part import builtin_part, load_part
from tests.polygons import random_polygon

#: Openings are compared with hand-derived critical openings (one atan each); the model partition
#: locates them by bisection to tilt.CRITICAL_TOL (1e-9), so 1e-7 is far above both.
OPENING_TOL = 1e-7

# "House" (the thesis's example part, Fig. 3.2 / 4.5: five stable edges): a square with a roof
HOUSE = [[0, 0], [2, 0], [2, 1.5], [1, 2.5], [0, 1.5]]


@functools.cache
def _part(name: str) -> Part:
    if name == "house":
        return Part.create(HOUSE, name="house")
    if name == "quad":
        return Part.create(QUAD, name="quad")
    return builtin_part(name)


@functools.cache
def _tables(name: str, sliding: bool = True):
    return outcome_tables(_part(name), sliding_transfer=sliding)


def _validate_independently(part: Part, h, sliding: bool = True) -> None:
    """Execute h's control polyline from every start; each must end in h.final."""
    assert h.found
    ctrl = list(h.controls)
    assert ctrl[0] == FLAT_POSE
    for s in h.starts:
        res = execute(part, s.edge, s.palm, ctrl, sliding_transfer=sliding, step=0.02)
        assert res.final is not None
        assert (res.final[0], res.final[1]) in {(n.edge, n.palm) for n in h.final}, (s, res)


def _check_steps(h) -> None:
    """Steps start at the flat pose, are continuous, pure tilts between baselines or
    fixed-theta squeezes along the horizontal palm's baseline (dbeta/dphi = eps/2)."""
    prev = FLAT_POSE
    tilts = [s for s in h.steps if s.motion == "tilt"]
    assert len(tilts) == len(h.motions)
    for s in h.steps:
        assert s.start == prev
        if s.motion == "tilt":
            assert s.start[0] == s.end[0]
        else:
            assert s.motion == "squeeze"
            dphi, dbeta = s.end[0] - s.start[0], s.end[1] - s.start[1]
            assert abs(abs(dbeta) - 0.5 * abs(dphi)) < 1e-12
        prev = s.end
    for mo, t in zip(h.motions, tilts, strict=True):
        assert t.start == (mo.opening, baseline_tilt(mo.palm, mo.opening))
        assert mo.tilt == ("cw" if mo.palm == "left" else "ccw")


# ----------------------------------------------------------------------------- symmetry
def test_rotation_group_of_builtins_and_asymmetric_parts():
    assert rotation_symmetry(_part("rectangle-3x2")) == (2, 2)
    assert rotation_symmetry(_part("square")) == (4, 1)
    assert rotation_symmetry(_part("triangle")) == (3, 1)
    assert rotation_symmetry(_part("hexagon")) == (6, 1)
    assert rotation_symmetry(_part("house"))[0] == 1  # mirror-symmetric only: no rotation
    sq = _part("square")
    moved = sq.transformed(angle=0.7, offset=(3.0, -2.0), scale=2.5)
    assert rotation_symmetry(moved) == (4, 1)
    off_cg = Part.create(sq.vertices, cg=[0.5, 0.45])
    assert rotation_symmetry(off_cg) == (1, 0)
    # a rectangle whose CG is off-centre along its long axis keeps no rotation either
    assert rotation_symmetry(Part.create(_part("rectangle-3x2").vertices, cg=[1.4, 1.0]))[0] == 1
    orb = state_orbits(_part("rectangle-3x2"))
    assert {n.edge for n in orb[next(iter(orb))]} in ({0, 2}, {1, 3})


# ----------------------------------------------------------------------------- node count
@pytest.mark.parametrize("name,n_stable,nodes", [("house", 5, 63), ("rectangle-3x2", 4, 31),
                                                 ("triangle", 3, 15)])
def test_full_power_set_graph_has_2_to_the_n_plus_1_minus_1_nodes(name, n_stable, nodes):
    part = _part(name)
    assert len(part.stable_edges) == n_stable
    g = power_set_graph(part, tables=_tables(name))
    assert len(g) == nodes == 2 ** (n_stable + 1) - 1
    # BFS on the full construction agrees with the search over reachable sets only
    h = home(part, tables=_tables(name))
    everything = frozenset(_tables(name).states)
    orbits = set(state_orbits(part).values())
    depth, frontier, seen = 0, {everything}, {everything}
    while not any(any(s <= o for o in orbits) for s in frontier):
        depth += 1
        frontier = {t for s in frontier for t in g[s].values()} - seen
        seen |= frontier
        assert frontier
    assert depth == len(h.motions)
    assert h.expanded <= nodes


# ----------------------------------------------------------------------------- rectangle
def test_rectangle_homes_modulo_pi_in_one_tilt_hand_derived():
    """notes/homing.md: from the flat pose a ccw tilt at phi in (a, pi/2 - a) or
    (pi/2 + a, pi - a), a = atan(2/3), brings every state to a long edge on the left palm."""
    part = _part("rectangle-3x2")
    t = _tables("rectangle-3x2")
    a = math.atan(2.0 / 3.0)
    good = [(a, math.pi / 2 - a), (math.pi / 2 + a, math.pi - a)]
    right = [mo for mo in t.motions if mo.palm == "right"]
    ends = sorted({mo.interval[0] for mo in right} | {mo.interval[1] for mo in right})
    assert np.allclose(ends, [0.0, a, math.pi / 2 - a, math.pi / 2 + a, math.pi - a, math.pi],
                       atol=OPENING_TOL)
    for mo in right:
        final = state_sets(t, [mo])[-1]
        homes = all(n.palm == "left" for n in final) and {n.edge for n in final} == {0, 2}
        assert homes == any(lo < mo.opening < hi for lo, hi in good), mo
    h = home(part, tables=t)
    assert h.found and h.symmetry == 2 and len(h.motions) == 1
    assert {n.edge for n in h.final} == {0, 2} and len({n.palm for n in h.final}) == 1
    assert "order 2" in h.reason
    _validate_independently(part, h)
    _check_steps(h)
    # the short edges cannot be told apart either: homing to 1:left gives its orbit {1, 3}
    g = home(part, "1:left", tables=t)
    assert g.found and [str(n) for n in g.final] == ["1:left", "3:left"]
    _validate_independently(part, g)


def test_rectangle_without_sliding_transfer():
    part = _part("rectangle-3x2")
    h = home(part, sliding_transfer=False, tables=_tables("rectangle-3x2", False))
    assert h.found and len(h.motions) == 1 and {n.edge for n in h.final} == {0, 2}
    _validate_independently(part, h, sliding=False)


# ----------------------------------------------------------------------------- the other palm
def test_states_on_the_other_palm_are_carried_as_the_model_says():
    """notes/homing.md: during the squeeze from the flat pose along the left baseline a part on
    (j, right) slides across the hinge onto (j, left) (sliding transfers allowed); without them
    it tips over its first vertex at the hinge onto (j - 1, left) iff phi < pi/2 + atan(h/s),
    else it stays pressed into the hinge and the tilt carries it down with its palm."""
    part = _part("rectangle-3x2")
    m = len(part.edges)
    for phi in (0.5, 1.5, 2.3, 2.5, 2.9):
        squeeze = [FLAT_POSE, (phi, baseline_tilt("left", phi))]
        tilt = squeeze + [(phi, baseline_tilt("right", phi))]
        for e in part.stable_edges:
            res = execute(part, e, "right", squeeze)
            assert res.final == (e, "left")
            edge = part.edges[e]
            tips = phi < math.pi / 2 + math.atan(edge.height / edge.foot)
            res = execute(part, e, "right", squeeze, sliding_transfer=False)
            assert res.final == (((e - 1) % m, "left") if tips else (e, "right")), (phi, e)
            if not tips:  # carried by its own palm, which ends horizontal
                end = execute(part, e, "right", tilt, sliding_transfer=False)
                assert end.final == (e, "right")
    # the search uses exactly these outcomes
    t = _tables("rectangle-3x2", False)
    mo = next(mo for mo in t.motions if mo.palm == "left" and mo.opening > 2.6)
    got = state_sets(t, [mo], starts=[Node(0, "right")])[-1]
    assert {(n.edge, n.palm) for n in got} == {(0, "right")}


# ----------------------------------------------------------------------------- orbits
@pytest.mark.parametrize("name,order", [("square", 4), ("triangle", 3), ("hexagon", 6)])
def test_regular_polygons_home_only_to_a_palm(name, order):
    part = _part(name)
    h = home(part, tables=_tables(name))
    assert h.found and h.symmetry == order
    assert len(h.final) == len(part.stable_edges) == order
    assert len({n.palm for n in h.final}) == 1
    assert "regular polygon" in h.reason and "orbit" in h.reason
    _validate_independently(part, h)
    _check_steps(h)
    g = home(part, "0:right", tables=_tables(name))
    assert g.found and {n.palm for n in g.final} == {"right"} and len(g.final) == order


# ----------------------------------------------------------------------------- friction
def test_friction_sequence_holds_for_every_smaller_mu():
    part = _part("house")
    t = _tables("house")
    found = {}
    for mu in (None, 0.6):
        h = found[mu] = home(part, mu=mu, tables=t)
        assert h.found
        if mu is None:
            continue
        _validate_independently(part, h)
        big = state_sets(t, h.motions, mu=mu)
        assert big[-1] <= frozenset(h.final)
        for small in (None, 0.0, 0.5 * mu, mu):
            sets = state_sets(t, h.motions, mu=small)
            assert all(a <= b for a, b in zip(sets, big, strict=True)), (mu, small)
            assert sets[-1] <= frozenset(h.final)
    # a larger mu can only make homing harder: the sequence never gets shorter
    assert len(found[None].motions) <= len(found[0.6].motions)


def test_friction_rolls_follow_the_ccw_numbering():
    """On the left palm (next tilt cw) the part rolls about the edge's second vertex onto edge
    j + 1; on the right palm about the first vertex onto edge j - 1 (mu above every mu_crit)."""
    from quasistatic.palms.homing import _rolls

    part = _part("house")
    assert Node(1, "left") in _rolls(part, Node(0, "left"), 100.0)
    assert Node(4, "right") in _rolls(part, Node(0, "right"), 100.0)
    assert _rolls(part, Node(0, "left"), None) == {Node(0, "left")}
    assert _rolls(part, Node(0, "left"), 0.0) == {Node(0, "left")}


# ----------------------------------------------------------------------------- random polygons
@pytest.mark.parametrize("seed", [3])
def test_validated_from_every_start_on_random_polygons(seed):
    rng = np.random.default_rng(seed)
    part = random_polygon(rng, 5)
    for sliding in (True, False):
        h = home(part, sliding_transfer=sliding)
        if h.found:
            assert rotation_symmetry(part)[0] == 1 and len(h.final) == 1
            _validate_independently(part, h, sliding)
            _check_steps(h)
            assert len(h.state_sets) == len(h.motions)
            sizes = [len(s) for s in h.state_sets]
            assert sizes == sorted(sizes, reverse=True)  # frictionless: sets never grow
        else:
            assert h.reason and h.reason.startswith("No homing sequence")


#: A near-regular 12-gon (all 12 edges stable, trivial rotation group): without sliding transfers
#: its reachable state sets grow 5-10 times per tilt (notes/homing.md section 4).
NEAR_REGULAR_12 = (Path(__file__).resolve().parent.parent / "examples" / "parts"
                   / "near-regular-12.json")


def test_full_power_set_graph_refuses_parts_with_many_stable_edges(monkeypatch):
    import quasistatic.palms.homing as homing

    assert homing.MAX_POWER_SET_EDGES == 12
    assert len(power_set_graph(_part("triangle"))) == 15  # small parts: built
    # the 12-gon is within the limit; one below it, it is refused before any work
    monkeypatch.setattr(homing, "MAX_POWER_SET_EDGES", 11)
    part = load_part(str(NEAR_REGULAR_12))
    with pytest.raises(InputError, match=r"part: .*12 stable edges.*at most 11 stable edges"):
        power_set_graph(part)
    with pytest.raises(InputError, match="part"):
        power_set_graph("triangle")


@pytest.mark.parametrize("sliding", [True, False])
def test_search_stops_at_max_sets_with_a_reason(sliding):
    part = load_part(str(NEAR_REGULAR_12))
    assert len(part.stable_edges) == 12 and rotation_symmetry(part)[0] == 1
    t = outcome_tables(part, sliding_transfer=sliding)
    h = home(part, sliding_transfer=sliding, tables=t, max_sets=300)
    assert not h.found and h.motions == () and h.expanded < 300 and h.created == 300
    assert "limit of 300 state sets" in h.reason and "at most 1 tilt(s)" in h.reason


def test_dominated_sets_change_neither_length_nor_slack(monkeypatch):
    """Skipping the sets that hold another's states (``_undominated``) against the plain BFS
    over every reachable set, on seeded random polygons in both device modes: the same answer,
    or a tie (same length, same smallest slack), never more sets expanded."""
    import quasistatic.palms.homing as homing

    rng = np.random.default_rng(11)
    parts = [random_polygon(rng, n) for n in (4, 5, 6)]
    cases = [(p, sl, mu) for p in parts for sl in (True, False) for mu in (None, 0.4)]
    pruned = [home(p, sliding_transfer=sl, mu=mu) for p, sl, mu in cases]
    monkeypatch.setattr(homing, "_undominated", lambda level, info, earlier: level)
    plain = [home(p, sliding_transfer=sl, mu=mu) for p, sl, mu in cases]
    assert sum(h.found for h in plain) >= 6  # the comparison has teeth
    for a, b in zip(pruned, plain, strict=True):
        assert a.found == b.found and a.expanded <= b.expanded
        assert a.expanded <= a.created <= b.created
        if b.found:
            assert len(a.motions) == len(b.motions)
            assert min(m.slack for m in a.motions) == min(m.slack for m in b.motions)
            assert set(a.final) <= set(b.final) or len(a.final) == len(b.final)
    assert sum(h.expanded for h in pruned) < sum(h.expanded for h in plain)


def test_rotating_moving_and_scaling_a_part_keeps_its_homing_sequence():
    """The device sees only the outline relative to the CG: a rigidly moved, scaled part homes
    in as many tilts with the same smallest slack, and where the search picks the same
    motions, to the same state sets, edge for edge. (Among equally good sequences the pick may
    differ: slacks equal to round-off order the motions either way, as for the house's two
    0.0103-rad intervals, or its mirror image's sequence on the other palms.)"""
    parts = [_part("quad"), _part("house"), *(random_polygon(np.random.default_rng(8), n)
                                              for n in (5, 6))]
    same = 0
    for part in parts:
        moved = part.transformed(angle=0.7, offset=(3.0, -2.0), scale=2.5)
        for sliding in (True, False):
            a, b = home(part, sliding_transfer=sliding), home(moved, sliding_transfer=sliding)
            assert a.found == b.found and len(a.motions) == len(b.motions)
            if not a.found:
                continue
            assert min(m.slack for m in b.motions) == pytest.approx(
                min(m.slack for m in a.motions), abs=OPENING_TOL)
            if [m.palm for m in a.motions] == [m.palm for m in b.motions] and np.allclose(
                    [m.opening for m in a.motions], [m.opening for m in b.motions],
                    atol=OPENING_TOL):
                same += 1
                assert a.final == b.final and a.state_sets == b.state_sets
    assert same >= 4


def test_mirroring_swaps_the_palms_of_a_homing_sequence():
    """A mirrored part homes in as many tilts with the same smallest slack, every motion's
    opening mirrored onto the other palm (the motions chosen among equally good sequences may
    differ: the search's tie order follows the palm names)."""
    from tests.test_graph import mirror_map

    rng = np.random.default_rng(21)
    swap = {"left": "right", "right": "left"}
    checked = 0
    for n in (4, 5, 6):
        part = random_polygon(rng, n)
        mir = part.mirrored()
        mp = mirror_map(part, mir)
        for sliding in (True, False):
            a = home(part, sliding_transfer=sliding)
            b = home(mir, sliding_transfer=sliding)
            assert a.found == b.found and a.symmetry == b.symmetry
            assert {(mp[s.edge], swap[s.palm]) for s in a.starts} == {
                (s.edge, s.palm) for s in b.starts}
            if not a.found:
                continue
            checked += 1
            assert len(a.motions) == len(b.motions)
            assert min(m.slack for m in b.motions) == pytest.approx(
                min(m.slack for m in a.motions), abs=OPENING_TOL)
            if [round(m.opening, 6) for m in a.motions] == [round(m.opening, 6)
                                                             for m in b.motions]:
                # the same openings: the same sequence, mirrored
                assert [m.palm for m in b.motions] == [swap[m.palm] for m in a.motions]
                assert {(s.edge, s.palm) for s in b.final} == {
                    (mp[s.edge], swap[s.palm]) for s in a.final}
    assert checked >= 3


@settings(deadline=None, max_examples=200)
@given(st.integers(1, 2 ** 12 - 1), st.sets(st.integers(1, 2 ** 12 - 1), max_size=40))
def test_subsets_in_enumerates_or_scans_alike(mask, masks):
    from quasistatic.palms.homing import _subsets_in

    want = {a for a in masks if a & ~mask == 0}
    assert set(_subsets_in(mask, masks)) == want
    assert set(_subsets_in(mask, dict.fromkeys(masks, 0))) == want


def test_undominated_drops_supersets_and_empty_sets():
    from quasistatic.palms.homing import _undominated

    a, b, c, empty = (0b0011, "left", None), (0b0111, "left", None), (0b0111, "right", None), (
        0, "left", None)
    info = {a: (0.2, None, 0), b: (0.1, None, 1), c: (0.3, None, 2), empty: (0.5, None, 3)}
    # b holds a's states with less slack: dropped; c has another palm; the empty set never
    # leads to a goal and dominates nothing
    assert _undominated([empty, b, a, c], info, {}) == [a, c]
    info[b] = (0.4, None, 1)  # more slack than a: kept
    assert _undominated([empty, b, a, c], info, {}) == [b, a, c]
    earlier = {("left", None): {0b0001}}  # a subset from an earlier level drops both
    assert _undominated([b, a, c], info, earlier) == [c]


# ----------------------------------------------------------------------------- input, CLI
def test_bad_input_and_unreachable_goals():
    part = _part("rectangle-3x2")
    t = _tables("rectangle-3x2")
    with pytest.raises(InputError, match="goal"):
        home(part, "0:middle", tables=t)
    with pytest.raises(InputError, match="goal"):
        home(part, "9:left", tables=t)
    with pytest.raises(InputError, match="mu"):
        home(part, mu=-1.0, tables=t)
    with pytest.raises(InputError, match="starts"):
        home(part, starts=["7:left"], tables=t)
    with pytest.raises(InputError, match="min_opening"):
        home(part, min_opening=4.0)
    with pytest.raises(InputError, match="tables"):
        home(part, sliding_transfer=False, tables=t)
    for bad in (0, -3, 2.5, True, "100"):
        with pytest.raises(InputError, match="max_sets"):
            home(part, tables=t, max_sets=bad)
    h = home(part, min_opening=math.pi)
    assert not h.found and "minimum opening" in h.reason
    # a known subset of starts: the two long edges on the right palm
    h = home(part, starts=["0:right", "2:right"], tables=t)
    assert h.found and len(h.starts) == 2


def test_cli_json_contract_and_errors(capsys, tmp_path):
    assert main(["home", "rectangle-3x2", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert list(doc)[:9] == ["found", "starts", "final", "motions", "steps", "state_sets",
                             "symmetry", "expanded", "reason"]  # then the CLI's "parameters"
    assert doc["found"] and doc["symmetry"] == 2 and len(doc["starts"]) == 8
    assert doc["steps"][0]["start"] == {"opening": math.pi, "tilt": 0.0}
    assert set(doc["motions"][0]) == {"tilt", "opening"}
    assert main(["home", "rectangle-3x2", "--mu", "-1", "--json"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "mu" in err
    assert main(["home", "rectangle-3x2", "--goal", "1:nowhere"]) == 2
    assert capsys.readouterr().err.count("\n") == 1
    assert main(["home", "rectangle-3x2", "--max-sets", "0"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "max_sets" in err
    assert main(["home", "rectangle-3x2", "--max-sets", "50", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["found"] and doc["parameters"]["max_sets"] == 50
    out = tmp_path / "home.png"
    assert main(["home", "square", "--plot", str(out)]) == 0
    assert "regular polygon" in capsys.readouterr().out and out.stat().st_size > 0


def test_cli_plot_without_matplotlib_is_one_line(capsys, tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "matplotlib", None)
    assert main(["home", "square", "--plot", str(tmp_path / "x.png")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "[plot]" in err
    assert not (tmp_path / "x.png").exists()


QUAD = [[0, 0], [3, 0], [2, 2], [0, 1]]


def _lemma9_openings(part: Part, edge: int, palm: str) -> list[float]:
    """phi* = pi/2 - (gamma_k - alpha_e) (left) or (gamma_k - alpha_e) - pi/2 (right), mod 2 pi,
    for the CG-to-vertex directions gamma_k (notes/cone-manipulator.md); those in (0, pi)."""
    d = part.edges[edge].direction
    alpha = math.atan2(d[1], d[0])
    out = []
    for v in part.hull_vertices - part.cg:
        rel = math.atan2(v[1], v[0]) - alpha
        x = (math.pi / 2 - rel if palm == "left" else rel - math.pi / 2) % (2 * math.pi)
        if 0 < x < math.pi:
            out.append(x)
    return sorted(out)


def test_quadrilateral_hand_derived_three_tilts():
    """notes/homing.md section 6: cw in (2.2091, 2.4711), ccw in (0.6648, 1.3961), cw in
    (2.2091, 2.4711) homes (0,0), (3,0), (2,2), (0,1) to 2:right; no two tilts do."""
    part = _part("quad")
    t = _tables("quad")
    assert rotation_symmetry(part) == (1, 0)
    for s, ivs in t.partitions.items():
        if (s.edge, s.palm) == (3, "right"):
            continue  # the one state where the model's partition differs from Lemma 9
        inner = [iv.hi for iv in ivs[:-1]]
        assert np.allclose(inner, _lemma9_openings(part, s.edge, s.palm), atol=OPENING_TOL)
    lo1 = math.pi / 2 + math.atan(3 / 17) + math.atan(1 / 2)
    hi1 = 1.5 * math.pi - math.atan(15 / 7) - math.atan(2)
    lo2 = next(iv.hi for iv in t.partitions[Node(2, "right")] if iv.lo == 0.0)
    hi2 = next(iv.hi for iv in t.partitions[Node(0, "right")] if iv.lo == 0.0)
    assert (round(lo1, 4), round(hi1, 4), round(lo2, 4), round(hi2, 4)) == (
        2.2091, 2.4711, 0.6648, 1.3961)
    h = home(part, tables=t)
    assert h.found and [str(n) for n in h.final] == ["2:right"] and h.reason is None
    assert [mo.tilt for mo in h.motions] == ["cw", "ccw", "cw"]
    for mo, (lo, hi) in zip(h.motions, [(lo1, hi1), (lo2, hi2), (lo1, hi1)], strict=True):
        assert lo < mo.opening < hi
    assert [[str(n) for n in s] for s in h.state_sets] == [
        ["0:right", "2:right"], ["1:left", "2:left"], ["2:right"]]
    _validate_independently(part, h)
    _check_steps(h)
    # no sequence of two tilts (alternating senses after the first) homes it
    for a in t.motions:
        for b in t.motions:
            if b.palm == a.palm:
                continue
            assert len(state_sets(t, [a, b])[-1]) > 1


def test_home_refuses_parts_beyond_max_graph_edges():
    from quasistatic.palms.graph import MAX_GRAPH_EDGES
    from quasistatic.palms.homing import home

    n = MAX_GRAPH_EDGES + 1
    part = Part.create([(math.cos(2 * math.pi * k / n), math.sin(2 * math.pi * k / n))
                        for k in range(n)], name=f"regular-{n}")
    with pytest.raises(InputError, match="MAX_GRAPH_EDGES"):
        home(part)


@pytest.mark.parametrize("angle", [0.003 + 2.0 * math.pi * k / 80 for k in (0, 5, 17, 41)])
def test_homing_the_rotated_triangle_is_homing_the_triangle(angle):
    """Rotating a part changes no homing sequence: the triangle, rotated, is homed by as many
    motions into as many final states. Its sequences tilt from the flat pose at pi, where the
    descent meets breakpoints of the two palms just within ANGLE_TOL of each other
    (``tests/test_energy.py``)."""
    tri = builtin_part("triangle")
    ref, got = home(tri), home(tri.transformed(angle=angle))
    assert got.found and ref.found
    assert (len(got.motions), len(got.final), got.symmetry) == (
        len(ref.motions), len(ref.final), ref.symmetry)
