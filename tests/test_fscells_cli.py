"""The ``fscells example`` and ``fscells check`` commands: contracts of issue 3.

Values are checked against the hand derivation of the block-finger example (c_3 = mu gamma mg/D,
D = alpha (1 - mu^2) - 2 mu x), export/check against the in-process report, and every bad-input
case exits with status 2 and one stderr line naming the field.
"""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys

import pytest

from fscells.analysis import analyze
from fscells.cli import main
from fscells.example import block_finger_system

KEYS = {"dimension", "contacts", "rank_ok", "effort_joints", "contact_forces", "forces_ok",
        "jamming_matrix", "jamming_possible", "first_order_stable", "passive", "reasons"}


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_example_default_json(capsys):
    code, out, err = run(capsys, "example", "block-finger", "--json")
    assert code == 0 and err == ""
    doc = json.loads(out)
    assert KEYS <= set(doc)
    assert doc["dimension"] == 2
    assert doc["contacts"] == ["palm-left", "palm-right", "finger"]
    assert doc["effort_joints"] == [] and doc["passive"] is True and doc["rank_ok"] is True
    # x = 0.5: c = ((3 + x)/4, 5 (1 - x)/4, sqrt(x^2 + 1)) / (3/2 - 2x)
    assert doc["contact_forces"] == pytest.approx([1.75, 1.25, math.sqrt(1.25) * 2])
    # 4 (x^2 + 1) / (4x - 3) twice, then 2 (2x + 1) gamma / (4x - 3)
    assert len(doc["jamming_matrix"]) == 1
    assert doc["jamming_matrix"][0] == pytest.approx([-5.0, -5.0, -2 * 2 * math.sqrt(1.25)])
    assert doc["forces_ok"] and doc["jamming_possible"] is False
    assert doc["first_order_stable"] is True and doc["reasons"] == []
    assert doc["parameters"] == {"x": 0.5, "mu": 0.5, "alpha": 1.0, "beta": 2.0, "mg": 1.0}


@pytest.mark.parametrize("argv,x,mu,alpha,beta,mg", [
    (["--x", "0.25"], 0.25, 0.5, 1.0, 2.0, 1.0),
    (["--x", "1.5", "--mg", "2"], 1.5, 0.5, 1.0, 2.0, 2.0),
    (["--mu", "0.3", "--alpha", "1.5", "--beta", "1"], 0.5, 0.3, 1.5, 1.0, 1.0),
])
def test_example_parameters(capsys, argv, x, mu, alpha, beta, mg):
    code, out, _ = run(capsys, "example", "block-finger", *argv, "--json")
    assert code == 0
    doc = json.loads(out)
    g = math.hypot(x, alpha)
    D = alpha * (1 - mu * mu) - 2 * mu * x
    assert doc["contact_forces"][2] == pytest.approx(mu * g * mg / D)
    assert doc["first_order_stable"] is bool(D > 0 and min(doc["contact_forces"]) > 0)


def test_example_text_report(capsys):
    code, out, _ = run(capsys, "example", "block-finger", "--x", "1.0")
    assert code == 0
    assert "first-order stable: NO" in out and "jamming possible (Thm. 2 LP): yes" in out
    assert "palm-left:n" in out and "(26) contact palm-left" in out
    code, out, _ = run(capsys, "example", "block-finger")
    assert "first-order stable: YES" in out and "passive" in out


@pytest.mark.parametrize("x,stable", [("0.6", True), ("1.5", False), ("0", False)])
def test_export_then_check(capsys, tmp_path, x, stable):
    # inside the FS-cell, beyond 3/4 (jamming possible) and at x = 0 (outside the
    # contact-formation cell: the geometry violation must survive the round trip)
    path = tmp_path / "bf.json"
    code, out, _ = run(capsys, "example", "block-finger", "--x", x, "--export", str(path),
                       "--json")
    assert code == 0 and path.exists()
    doc = json.loads(path.read_text())
    assert doc["format"] == "fscells-system"
    code2, out2, _ = run(capsys, "check", str(path), "--json")
    assert code2 == 0
    a, b = json.loads(out), json.loads(out2)
    a.pop("parameters")
    assert b.pop("parameters") == {"system": str(path)}
    assert a == b
    assert b["first_order_stable"] is stable and b["geometry_ok"] is (x != "0")
    code3, out3, _ = run(capsys, "check", str(path))
    assert code3 == 0 and ("first-order stable: YES" in out3) is stable


def test_sweep_json_list(capsys):
    code, out, _ = run(capsys, "example", "block-finger", "--sweep", "x=0.25:1.5:0.25", "--json")
    assert code == 0
    docs = json.loads(out)
    assert isinstance(docs, list) and len(docs) == 6
    xs = [d["parameters"]["x"] for d in docs]
    assert xs == pytest.approx([0.25, 0.5, 0.75, 1.0, 1.25, 1.5])
    assert [d["first_order_stable"] for d in docs] == [True, True, False, False, False, False]
    assert docs[2]["contact_forces"] is None and docs[2]["rank_ok"] is False
    for d in docs:
        assert KEYS <= set(d)


def test_sweep_from_zero_reports_the_cell_boundary(capsys):
    code, out, _ = run(capsys, "example", "block-finger", "--sweep", "x=0:1:0.25", "--json")
    docs = json.loads(out)
    assert code == 0 and len(docs) == 5
    assert docs[0]["first_order_stable"] is False and docs[0]["geometry_ok"] is False
    assert [d["first_order_stable"] for d in docs[1:]] == [True, True, False, False]


def test_sweep_other_parameters(capsys):
    code, out, _ = run(capsys, "example", "block-finger", "--sweep", "mu=0:0.6:0.3", "--x",
                       "0.5", "--json")
    docs = json.loads(out)
    assert code == 0 and [d["parameters"]["mu"] for d in docs] == pytest.approx([0, 0.3, 0.6])
    # mu = 0.6, x = 0.5: D = 0.64 - 0.6 > 0 -> still stable; mu = 0: finger force 0 -> not
    assert [d["first_order_stable"] for d in docs] == [False, True, True]
    code, out, _ = run(capsys, "example", "block-finger", "--sweep", "mg=1:3:1", "--json")
    assert code == 0 and len(json.loads(out)) == 3
    code, out, _ = run(capsys, "example", "block-finger", "--sweep", "x=0.1:0.3:0.1")
    assert code == 0 and "block-finger sweep over x (3 values)" in out


@pytest.mark.parametrize("spec", ["x=1:0:1", "x=0:1", "q=0:1:0.1", "x=a:1:0.1", "x=0:1:0",
                                  "x=0:1:-0.1", "x", "x=0:1:1e-9"])
def test_malformed_sweep(capsys, spec):
    code, out, err = run(capsys, "example", "block-finger", "--sweep", spec, "--json")
    assert code == 2 and out == ""
    assert len(err.strip().splitlines()) == 1 and "--sweep" in err


@pytest.mark.parametrize("argv,field", [
    (["--mu", "-0.5"], "mu"),
    (["--x", "nan"], "x"),
    (["--x", "abc"], "--x"),
    (["--alpha", "-1"], "alpha"),
])
def test_bad_example_parameters(capsys, argv, field):
    code, out, err = run(capsys, "example", "block-finger", *argv)
    assert code == 2 and out == "" and len(err.strip().splitlines()) == 1 and field in err


def test_unknown_example_and_export_with_sweep(capsys, tmp_path):
    code, _, err = run(capsys, "example", "three-fingers")
    assert code == 2 and len(err.strip().splitlines()) == 1
    code, _, err = run(capsys, "example", "block-finger", "--sweep", "x=0.1:0.2:0.1",
                       "--export", str(tmp_path / "a.json"))
    assert code == 2 and "--export" in err
    code, _, err = run(capsys, "example", "block-finger", "--export",
                       str(tmp_path / "missing-dir" / "a.json"))
    assert code == 2 and "directory" in err


def _write(tmp_path, doc, name="sys.json"):
    p = tmp_path / name
    p.write_text(doc if isinstance(doc, str) else json.dumps(doc))
    return str(p)


@pytest.mark.parametrize("mutate,field", [
    (lambda d: d["contacts"][0].update(w_n=[0, 1]), "w_n"),                     # shapes
    (lambda d: d["contacts"][1].update(mu=-0.2), "mu"),                         # mu < 0
    (lambda d: [c.update(mu=0.0) for c in d["contacts"]]
     and d["contacts"][0].update(interaction="rolling"), "rolling"),            # frictionless
    (lambda d: d["contacts"][2].update(j_n={"wrist": 1.0}), "wrist"),          # unknown joint
    (lambda d: d["g_man"].update(elbow=0.0), "elbow"),                          # unknown joint
    (lambda d: d["contacts"][0].update(name="finger"), "unique"),              # duplicate name
    (lambda d: d.update(dimension="2"), "dimension"),
])
def test_check_bad_files(capsys, tmp_path, mutate, field):
    doc = block_finger_system().to_dict()
    mutate(doc)
    code, out, err = run(capsys, "check", _write(tmp_path, doc), "--json")
    assert code == 2 and out == ""
    assert len(err.strip().splitlines()) == 1 and field in err


def test_check_malformed_json_and_missing_file(capsys, tmp_path):
    code, _, err = run(capsys, "check", _write(tmp_path, "{\"dimension\": 2,,}"))
    assert code == 2 and "valid JSON" in err and len(err.strip().splitlines()) == 1
    code, _, err = run(capsys, "check", str(tmp_path / "nope.json"))
    assert code == 2 and "SYSTEM.json" in err
    code, _, err = run(capsys, "check", _write(tmp_path, "[1, 2]"))
    assert code == 2 and "system" in err


def test_check_hand_written_spatial_file(capsys, tmp_path):
    """A 3-2-1 fixture typed as frames only (wrenches computed): hand answer F = (1/4, 1/4, 1/2)
    of the weight on the floor, the walls carry the horizontal gravity parts."""
    pts = [([0.2, 0.2, 0], [0, 0, 1]), ([0.8, 0.2, 0], [0, 0, 1]), ([0.5, 0.8, 0], [0, 0, 1]),
           ([0, 0.2, 0.5], [1, 0, 0]), ([0, 0.8, 0.5], [1, 0, 0]), ([0.5, 0, 0.5], [0, 1, 0])]
    contacts = []
    for k, (p, n) in enumerate(pts):
        t = n[-1:] + n[:-1]
        o = [n[1] * t[2] - n[2] * t[1], n[2] * t[0] - n[0] * t[2], n[0] * t[1] - n[1] * t[0]]
        contacts.append({"name": f"c{k}", "interaction": "sliding", "mu": 0.0, "point": p,
                         "n": n, "t": t, "o": o})
    g, cg = [-0.2, -0.3, -1.0], [0.5, 0.5, 0.5]
    moment = [cg[1] * g[2] - cg[2] * g[1], cg[2] * g[0] - cg[0] * g[2],
              cg[0] * g[1] - cg[1] * g[0]]
    doc = {"format": "fscells-system", "version": 1, "dimension": 3, "joints": [],
           "contacts": contacts, "g_obj": g + moment}
    code, out, _ = run(capsys, "check", _write(tmp_path, doc), "--json")
    assert code == 0
    r = json.loads(out)
    assert r["dimension"] == 3 and r["first_order_stable"] and r["passive"]
    assert r["contact_forces"] == pytest.approx([0.25, 0.25, 0.5, 0.1, 0.1, 0.3])


def test_python_m_fscells_matches_library(tmp_path):
    env = dict(os.environ, PYTHONPATH=os.getcwd())
    proc = subprocess.run([sys.executable, "-m", "fscells", "example", "block-finger", "--x",
                           "0.4", "--json"], capture_output=True, text=True, env=env, check=False)
    assert proc.returncode == 0, proc.stderr
    doc = json.loads(proc.stdout)
    want = analyze(block_finger_system(x=0.4)).to_dict()
    doc.pop("parameters")
    assert doc == json.loads(json.dumps(want))
