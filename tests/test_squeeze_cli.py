"""``fscells squeeze``, ``fscells plan``, ``fscells graph``: contracts, jam-aware plans, bad input.

A jam-aware plan at high mu contains no squeeze that may jam (and is validated in the model);
``report`` is exactly what ``fscells check --json`` prints for the exported system; every
bad-input case exits 2 with one stderr line.
"""

from __future__ import annotations

import json
import math
import sys

import numpy as np
import pytest

from fscells.cli import main
from fscells.device import annotate_plan, jam_aware_plan, squeeze_graph
from quasistatic.palms.simulate import execute
from tests.polygons import random_polygon

SQUEEZE_KEYS = {"part", "edge", "palm", "opening", "mu", "closing", "contacts",
                "first_order_stable", "jamming_possible", "mu_jam", "degenerate", "report"}
JAMMING_KEYS = {"closing", "first_order_stable", "jamming_possible", "mu_jam", "configurations"}

#: "High" friction for the jam-aware plans: mu_jam = tan(phi / 2) of a corner squeeze reaches 1
#: only at phi = pi / 2, so most closing squeezes may jam at this mu.
HIGH_MU = 1.0


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_squeeze_json_contract_and_export_check_round_trip(capsys, tmp_path):
    f = tmp_path / "sq.json"
    code, out, err = run(capsys, "squeeze", "rectangle-3x2", "--edge", "0", "--palm", "right",
                         "--opening", "1.2", "--mu", "0.5", "--json", "--export", str(f))
    assert code == 0 and err == ""
    doc = json.loads(out)
    assert set(doc) == SQUEEZE_KEYS | {"parameters"}  # every JSON document carries its run's
    assert (doc["part"], doc["edge"], doc["palm"], doc["opening"], doc["mu"], doc["closing"]) == (
        "rectangle-3x2", 0, "right", 1.2, 0.5, True)
    assert [set(c) for c in doc["contacts"]] == [{"name", "palm", "vertex", "point"}] * 3
    assert [(c["palm"], c["vertex"]) for c in doc["contacts"]] == [
        ("right", 0), ("right", 1), ("left", 3)]
    x = 2 / math.tan(1.2)                      # the corner (0, 2) on the left palm
    assert np.allclose(doc["contacts"][2]["point"], [x, 2.0])
    assert doc["first_order_stable"] is True and doc["jamming_possible"] is False
    assert doc["mu_jam"] == pytest.approx(math.tan(0.6)) and doc["degenerate"] is None
    code, out2, _ = run(capsys, "check", str(f), "--json")
    checked = json.loads(out2)
    checked.pop("parameters")  # the check run's own (its system file)
    assert code == 0 and checked == doc["report"]
    code, text, _ = run(capsys, "squeeze", "rectangle-3x2", "--edge", "0", "--palm", "right",
                        "--opening", "1.2", "--mu", "0.8")
    assert code == 0 and "first-order stable: no; jamming possible: yes" in text


def test_squeeze_degenerate_and_opening(capsys):
    code, out, _ = run(capsys, "squeeze", "rectangle-3x2", "--edge", "0", "--palm", "left",
                       "--opening", "2.0", "--mu", "0.5", "--json")
    doc = json.loads(out)
    assert code == 0 and doc["degenerate"].startswith("vertex-vertex") and doc["mu_jam"] is None
    code, out, _ = run(capsys, "squeeze", "square", "--edge", "0", "--palm", "left",
                       "--opening", "1.0", "--mu", "0.5", "--opening-squeeze", "--json")
    doc = json.loads(out)
    assert doc["closing"] is False and doc["jamming_possible"] is False


@pytest.mark.parametrize("argv", [
    ["squeeze", "rectangle-3x2", "--edge", "0", "--palm", "middle", "--opening", "1",
     "--mu", "0.5"],
    ["squeeze", "rectangle-3x2", "--edge", "0", "--palm", "left", "--opening", "0", "--mu", "0.5"],
    ["squeeze", "rectangle-3x2", "--edge", "0", "--palm", "left", "--opening", "3.5",
     "--mu", "0.5"],
    ["squeeze", "rectangle-3x2", "--edge", "0", "--palm", "left", "--opening", "1",
     "--mu", "-1"],
    ["squeeze", "no-such-part", "--edge", "0", "--palm", "left", "--opening", "1", "--mu", "0.5"],
    ["squeeze", "TRAPEZOID", "--edge", "2", "--palm", "left", "--opening", "1", "--mu", "0.5"],
    ["plan", "rectangle-3x2", "--start", "0:left", "--goal", "3:any", "--mu", "-0.1"],
    ["plan", "no-such-part", "--start", "0:left", "--goal", "3:any", "--mu", "0.1"],
    ["graph", "rectangle-3x2", "--mu", "-2"],
    ["graph", "rectangle-3x2", "--mu", "nan"],
])
def test_bad_input_exits_2_with_one_line(capsys, tmp_path, argv):
    trap = tmp_path / "trap.json"
    trap.write_text(json.dumps({"vertices": [[0, 0], [4, 0], [0.5, 1], [0, 1]]}))
    argv = [str(trap) if a == "TRAPEZOID" else a for a in argv]
    code, out, err = run(capsys, *argv, "--json")
    assert code == 2 and out == "" and len(err.strip().splitlines()) == 1
    assert "Traceback" not in err


def _closing_squeezes(p):
    return [w for s, w in zip(p.plan.steps, p.jamming, strict=True) if s.motion == "squeeze"
            and w.closing]


def test_jam_aware_plans_at_high_mu_have_no_jamming_squeeze():
    """On seeded random polygons: every found jam-aware plan executes in the model to its goal
    and none of its closing squeezes may jam; some plain plans had such squeezes."""
    from quasistatic.palms.plan import plan

    rng = np.random.default_rng(21)
    plain_jams = found = 0
    for _ in range(2):
        part = random_polygon(rng, 6)
        st = part.stable_edges
        for s, g in ((st[0], st[-1]), (st[-1], st[len(st) // 2])):
            p = jam_aware_plan(part, f"{s}:left", f"{g}:any", HIGH_MU)
            plain = plan(part, f"{s}:left", f"{g}:any")
            if plain.found:
                plain_jams += sum(w.jamming_possible is True
                                  for w in annotate_plan(part, plain, HIGH_MU))
            if not p.found:
                assert "jam" in p.plan.reason or "No path" in p.plan.reason
                continue
            found += 1
            assert all(w.jamming_possible is not True for w in _closing_squeezes(p))
            if p.plan.steps:
                res = execute(part, s, "left", list(p.plan.controls))
                assert tuple(res.final) == (p.plan.path[-1].edge, p.plan.path[-1].palm)
    assert found >= 2 and plain_jams >= 1


def test_plan_json_contract(capsys):
    code, out, err = run(capsys, "plan", "rectangle-3x2", "--start", "0:left", "--goal", "3:any",
                         "--mu", "0.3", "--json")
    assert code == 0 and err == ""
    doc = json.loads(out)
    assert {"found", "path", "steps", "reason"} <= set(doc) and doc["found"] is True
    for step in doc["steps"]:
        assert set(step["jamming"]) == JAMMING_KEYS
        if step["motion"] == "tilt":
            assert step["jamming"]["first_order_stable"] is None
            assert step["jamming"]["configurations"] == 0
    assert any(s["motion"] == "squeeze" and s["jamming"]["closing"] for s in doc["steps"])


def test_graph_json_contract_and_annotations(capsys):
    code, out, err = run(capsys, "graph", "rectangle-3x2", "--mu", "0.5", "--json")
    assert code == 0 and err == ""
    doc = json.loads(out)
    assert {"nodes", "arcs", "components", "orientable"} <= set(doc)
    for node in doc["nodes"]:
        assert set(node["squeeze"]) == {"fs_openings", "mu_jam"}
        if node["edge"] in (0, 2):  # the long edges: corner squeezes, mu_jam = tan(phi/2)
            assert node["squeeze"]["fs_openings"] == [
                [pytest.approx(2 * math.atan(0.5), abs=1e-8), pytest.approx(math.pi / 2,
                                                                            abs=1e-8)]]
            for phi, v in node["squeeze"]["mu_jam"]:
                assert (v is None) == (phi > math.pi / 2)
                if v is not None:
                    assert v == pytest.approx(math.tan(phi / 2), abs=1e-12)


def test_graph_annotations_agree_with_single_squeezes():
    from fscells.device import squeeze

    part = random_polygon(np.random.default_rng(8), 7)
    sg = squeeze_graph(part, 0.4)
    for sq in sg.squeeze:
        for lo, hi in sq.fs_openings:
            mid = 0.5 * (lo + hi)
            assert squeeze(part, sq.node.edge, sq.node.palm, mid, 0.4).first_order_stable
        for phi, v in sq.mu_jam[::6]:
            r = squeeze(part, sq.node.edge, sq.node.palm, phi, 0.4)
            assert (r.mu_jam is None and v is None) or r.mu_jam == pytest.approx(v, abs=1e-12)


def test_graph_plot_and_missing_matplotlib(capsys, tmp_path, monkeypatch):
    f = tmp_path / "g.png"
    code, _, err = run(capsys, "graph", "square", "--mu", "0.5", "--plot", str(f))
    assert code == 0 and f.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    for name in ("matplotlib", "matplotlib.figure"):  # None in sys.modules: import fails
        monkeypatch.setitem(sys.modules, name, None)
    code, out, err = run(capsys, "graph", "square", "--mu", "0.5", "--plot",
                         str(tmp_path / "h.png"))
    assert code == 2 and "[plot]" in err and len(err.strip().splitlines()) == 1


def test_jam_openings_and_the_predicate_agree_with_single_squeezes_and_walks():
    """Inside a jam interval a closing squeeze may jam, between them it may not; a squeeze the
    predicate accepts has no sampled opening of its walk where jamming is possible."""
    from fscells.device import baseline_shape, squeeze, squeeze_predicate, squeeze_walk
    from fscells.device.annotate import jam_openings
    from quasistatic.palms.graph import Node

    rng = np.random.default_rng(9)
    part = random_polygon(rng, 7)
    accept = squeeze_predicate(part, 0.6)
    rejected = 0
    for e in part.stable_edges:
        for palm in ("left", "right"):
            jams = jam_openings(baseline_shape(part, e, palm), 0.6)
            ends = [0.0, *[x for iv in jams for x in iv], math.pi]
            for lo, hi in zip(ends[:-1], ends[1:], strict=True):
                if hi - lo < 1e-3:
                    continue
                r = squeeze(part, e, palm, 0.5 * (lo + hi), 0.6)
                inside = any(a <= lo and hi <= b for a, b in jams)
                assert (r.jamming_possible is True) == inside
            for p0, p1 in rng.uniform(0.05, math.pi - 0.05, (6, 2)):
                start, end = max(p0, p1), min(p0, p1)
                ok = accept(Node(e, palm), (start, 0.0), (end, 0.0))
                w = squeeze_walk(part, e, palm, start, end, 0.6)
                rejected += not ok
                if ok:
                    assert w.jamming_possible is not True
    assert rejected >= 1


def _verdict_text(x):
    return "-" if x is None else ("yes" if x else "no") if isinstance(x, bool) else f"{x:.6g}"


def test_squeeze_text_line_matches_the_json_also_for_null_verdicts(capsys):
    """The text report's verdict line says what the JSON says, and "-" where the JSON has null:
    an opening squeeze (no first-order verdict), a part at the hinge (degenerate, no jamming
    verdict) and a closing squeeze stable for every mu up to MU_JAM_MAX (no mu_jam)."""
    nulls = set()
    for opening in ("0.6", "1.2", "2.0", "2.6"):
        for kind in ((), ("--opening-squeeze",)):
            argv = ["squeeze", "rectangle-3x2", "--edge", "0", "--palm", "left", "--opening",
                    opening, "--mu", "0.3", *kind]
            code, text, err = run(capsys, *argv)
            assert code == 0 and err == ""
            code, out, _ = run(capsys, *argv, "--json")
            doc = json.loads(out)
            keys = ("first_order_stable", "jamming_possible", "mu_jam")
            nulls |= {k for k in keys if doc[k] is None}
            assert (f"first-order stable: {_verdict_text(doc['first_order_stable'])}; jamming "
                    f"possible: {_verdict_text(doc['jamming_possible'])}; mu_jam: "
                    f"{_verdict_text(doc['mu_jam'])}\n") in text
    assert nulls == {"first_order_stable", "jamming_possible", "mu_jam"}
