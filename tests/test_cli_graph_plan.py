"""The ``graph`` and ``plan`` commands: JSON contracts, text output, bad input, --plot."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

from quasistatic.cli import main
from quasistatic.palms.graph import transition_graph
from quasistatic.palms.plan import plan
from quasistatic.part import builtin_part

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def run(argv, capsys):
    code = main(argv)
    out, err = capsys.readouterr()
    return code, out, err


def test_graph_json_contract(capsys):
    code, out, err = run(["graph", "rectangle-3x2", "--mu", "0.5", "--json"], capsys)
    assert code == 0 and err == ""
    doc = json.loads(out)
    assert set(doc) == {"nodes", "arcs", "components", "orientable", "parameters"}
    assert doc["parameters"]["mu"] == 0.5 and doc["parameters"]["part"]["cg"] == [1.5, 1.0]
    assert {tuple(sorted(n)) for n in doc["nodes"]} == {
        ("edge", "frictionally_unstable", "mu_crit", "palm")}
    assert all(isinstance(n["frictionally_unstable"], bool) for n in doc["nodes"])
    a = doc["arcs"][0]
    assert set(a) == {"from", "to", "tilt", "openings"} and a["tilt"] in ("cw", "ccw")
    # the CLI is a thin layer: same document as the Python call
    py = transition_graph(builtin_part("rectangle-3x2"), mu=0.5).to_dict()
    doc.pop("parameters")
    assert doc == json.loads(json.dumps(py))


def test_graph_without_mu_has_null_flags(capsys):
    code, out, _ = run(["graph", "triangle", "--no-sliding-transfer", "--json"], capsys)
    doc = json.loads(out)
    assert code == 0 and all(n["frictionally_unstable"] is None for n in doc["nodes"])
    assert doc["orientable"] is False and len(doc["components"]) == 3


def test_graph_min_opening_and_text(capsys):
    code, out, _ = run(["graph", "square", "--min-opening", "0.5"], capsys)
    assert code == 0 and "transition graph of square" in out and "min opening 0.5" in out
    assert "strongly connected components" in out


def test_plan_json_contract(capsys):
    code, out, err = run(["plan", "rectangle-3x2", "--start", "0:left", "--goal", "1:any",
                          "--json"], capsys)
    assert code == 0 and err == ""
    doc = json.loads(out)
    assert set(doc) == {"found", "path", "steps", "reason", "parameters"}
    assert (doc["parameters"]["start"], doc["parameters"]["goal"]) == ("0:left", "1:any")
    assert doc["found"] is True and doc["reason"] is None
    assert doc["path"][0] == {"edge": 0, "palm": "left"} and doc["path"][-1]["edge"] == 1
    py = plan(builtin_part("rectangle-3x2"), "0:left", "1:any").to_dict()
    doc.pop("parameters")
    assert doc == json.loads(json.dumps(py))


def test_plan_not_found_is_exit_0(capsys):
    code, out, _ = run(["plan", "triangle", "--start", "0:left", "--goal", "0:right",
                        "--no-sliding-transfer", "--json"], capsys)
    doc = json.loads(out)
    assert code == 0 and doc["found"] is False and doc["reason"].startswith("No path")
    code, out, _ = run(["plan", "triangle", "--start", "0:left", "--goal", "0:right",
                        "--no-sliding-transfer"], capsys)
    assert code == 0 and "not found" in out and "reason:" in out


def test_plan_text(capsys):
    code, out, _ = run(["plan", "square", "--start", "0:left", "--goal", "2:left"], capsys)
    assert code == 0 and "path: 0:left ->" in out and "tilt" in out


@pytest.mark.parametrize("argv", [
    ["plan", "square", "--start", "5:left", "--goal", "1:any"],        # out of range
    ["plan", "square", "--start", "0-left", "--goal", "1:any"],        # malformed
    ["plan", "square", "--start", "0:left", "--goal", "1:top"],        # malformed goal
    ["plan", "square", "--start", "0:left", "--goal", "1:any", "--min-opening", "4"],
    ["plan", "square", "--start", "0:left", "--goal", "1:any", "--min-opening", "-1"],
    ["plan", "square", "--start", "0:left"],                            # missing --goal
    ["graph", "square", "--min-opening", "3.5"],
    ["graph", "square", "--min-opening", "0"],                         # outside (0, pi]
    ["graph", "square", "--min-opening", "nan"],
    ["graph", "square", "--mu", "-0.1"],
    ["graph", "no-such-part"],
])
def test_bad_input_exit_2_one_line(argv, capsys):
    code, out, err = run(argv + ["--json"], capsys)
    assert code == 2 and out == ""
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err


def test_unstable_start_edge_exit_2(tmp_path, capsys):
    part = tmp_path / "chamfer.json"
    part.write_text(json.dumps({"name": "chamfer",
                                "vertices": [[0, 0], [1, 0], [1, 0.7], [0.98, 1], [0, 1]]}))
    code, _, err = run(["plan", str(part), "--start", "2:left", "--goal", "0:any"], capsys)
    assert code == 2 and "stable edge" in err and len(err.strip().splitlines()) == 1


def test_plot_options_write_files(tmp_path, capsys):
    pytest.importorskip("matplotlib")
    g_png = tmp_path / "graph.png"
    p_png = tmp_path / "plan.png"
    assert run(["graph", "triangle", "--plot", str(g_png)], capsys)[0] == 0
    assert run(["plan", "square", "--start", "0:left", "--goal", "2:left", "--plot",
                str(p_png)], capsys)[0] == 0
    for f in (g_png, p_png):
        assert f.exists() and f.stat().st_size > 1000
    assert not [p for p in os.listdir(tmp_path) if p.startswith(".tmp-")]  # atomic writes


def test_python_m_entry_point():
    res = subprocess.run([sys.executable, "-m", "quasistatic", "graph", "square", "--json"],
                         capture_output=True, text=True, cwd=ROOT, timeout=60,
                         env={**os.environ, "MPLBACKEND": "Agg"})
    assert res.returncode == 0 and json.loads(res.stdout)["orientable"] is True


def test_graph_compare_json_contract(tmp_path, capsys):
    """``--compare`` adds lemma9_differences (from, opening [lo, hi], lemma9, model) and keeps
    every other key; the plain document has no such key."""
    f = tmp_path / "pentagon.json"
    f.write_text(json.dumps({"name": "pentagon", "vertices": [
        [1.17, 0.625], [0.841, 0.993], [0.329, 0.765], [-0.231, -0.808], [0.002, -0.945]],
        "cg": [0.551, 0.364]}))
    code, out, err = run(["graph", str(f), "--compare", "--json"], capsys)
    assert code == 0 and err == ""
    doc = json.loads(out)
    assert set(doc) == {"nodes", "arcs", "components", "orientable", "parameters",
                        "lemma9_differences"}
    assert doc["lemma9_differences"]
    for d in doc["lemma9_differences"]:
        assert set(d) == {"from", "opening", "lemma9", "model"}
        assert d["opening"][0] < d["opening"][1]
        assert d["lemma9"] != d["model"]
    code, out, _ = run(["graph", str(f), "--compare"], capsys)
    assert code == 0 and "Lemma 9 vs the model" in out
    code, out, _ = run(["graph", "square", "--json"], capsys)
    assert "lemma9_differences" not in json.loads(out)
    code, out, _ = run(["graph", "square", "--method", "lemma9", "--json"], capsys)
    assert code == 0 and set(json.loads(out)) == {"nodes", "arcs", "components", "orientable",
                                                  "parameters"}
