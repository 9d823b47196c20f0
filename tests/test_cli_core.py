"""The ``mu-crit`` and ``motions`` commands: JSON contracts, Table 4.3 text layout, bad input.

Every bad-input case of the issue exits with status 2 and one stderr line naming the field, the
value and the expectation, and the Python API raises InputError with the same message.
"""

import json
import math
import os
import subprocess
import sys

import pytest

from quasistatic import InputError, feasible_motions, load_part, mu_crit_table
from quasistatic.cli import main

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def _run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_mu_crit_json_contract(capsys):
    code, out, err = _run(capsys, "mu-crit", "rectangle-3x2", "--mu", "0.2", "--mu", "0.9",
                          "--json")
    assert code == 0 and err == ""
    doc = json.loads(out)
    assert set(doc) == {"part", "edges", "parameters"}
    # the resolved inputs: the part with its CG and rho (defaults: centroid, uniform lamina)
    assert doc.pop("parameters") == {
        "part": {"name": "rectangle-3x2", "source": "rectangle-3x2", "cg": [1.5, 1.0],
                 "radius_of_gyration": pytest.approx(math.sqrt(13 / 12))},
        "mu": ["0.2", "0.9"]}
    assert doc == json.loads(json.dumps(mu_crit_table(load_part("rectangle-3x2"),
                                                      ("0.2", "0.9")).to_dict()))
    e1 = doc["edges"][1]
    assert set(e1) == {"edge", "vertices", "stable", "mu_crit", "behavior"}
    assert e1["behavior"] == {"0.2": {"left": "slide", "right": "slide"},
                              "0.9": {"left": "roll", "right": "roll"}}
    # keys exactly as given on the command line
    code, out, _ = _run(capsys, "mu-crit", "square", "--mu", "0.50", "--mu", "1e0", "--json")
    assert list(json.loads(out)["edges"][0]["behavior"]) == ["0.50", "1e0"]
    code, out, _ = _run(capsys, "mu-crit", "square", "--json")
    assert json.loads(out)["edges"][0]["behavior"] == {}


def test_mu_crit_text_is_table_4_3_layout(capsys):
    code, out, _ = _run(capsys, "mu-crit", "rectangle-3x2", "--mu", "0.2", "--mu", "0.9")
    assert code == 0
    lines = out.splitlines()
    header = next(line for line in lines if line.startswith("Side"))
    assert header.split()[:4] == ["Side", "edge", "vertices", "mu_crit"]
    assert "mu = 0.2" in header and "mu = 0.9" in header
    rows = [line.split() for line in lines if line[:2] in ("a ", "b ")]
    assert ["a", "0", "[0,", "1]", "1.5", "slide", "slide"] in rows
    assert ["b", "1", "[1,", "2]", "0.667", "slide", "roll"] in rows
    assert "right palm" in out and "left palm" in out


def test_motions_json_contract(capsys):
    code, out, _ = _run(capsys, "motions", "rectangle-3x2", "--edge", "0", "--tilt", "-0.3",
                        "--mu", "0.5", "--json")
    assert code == 0
    doc = json.loads(out)
    params = doc.pop("parameters")
    assert (params["edge"], params["tilt"], params["mu"]) == (0, -0.3, 0.5)
    assert params["part"]["cg"] == [1.5, 1.0]
    assert doc == {"feasible": [{"motion": "stick", "modes": "ff", "center": None,
                                 "sense": None}], "classes_tested": 12}
    code, out, _ = _run(capsys, "motions", "rectangle-3x2", "--edge", "1", "--tilt", "0.8",
                        "--mu", "0.9", "--json")
    (m,) = json.loads(out)["feasible"]
    assert set(m) == {"motion", "modes", "center", "sense"}
    assert (m["motion"], m["modes"], m["sense"]) == ("roll", "fb", "ccw")
    assert m["center"] == pytest.approx([3.0, 0.0])
    api = feasible_motions(load_part("rectangle-3x2"), 1, 0.8, 0.9).to_dict()
    assert api["classes_tested"] == 12 and api["feasible"][0]["modes"] == "fb"
    code, out, _ = _run(capsys, "motions", "rectangle-3x2", "--edge", "1", "--tilt", "0.8",
                        "--mu", "0.9")
    assert code == 0 and "roll" in out and "fb" in out


def _part_file(tmp_path, doc, name="part.json"):
    p = tmp_path / name
    p.write_text(doc if isinstance(doc, str) else json.dumps(doc))
    return str(p)


BAD = {
    "fewer than 3 vertices": ({"vertices": [[0, 0], [1, 0]]}, "part.vertices", "at least 3"),
    "clockwise": ({"vertices": [[0, 0], [0, 1], [1, 0]]}, "part.vertices", "counterclockwise"),
    "zero area": ({"vertices": [[0, 0], [1, 1], [2, 2]]}, "part.vertices", "non-zero area"),
    "duplicate vertices": ({"vertices": [[0, 0], [1, 0], [1, 0], [0, 1]]}, "part.vertices",
                           "distinct"),
    "cg outside the hull": ({"vertices": [[0, 0], [1, 0], [0, 1]], "cg": [3, 3]}, "part.cg",
                            "inside"),
    "malformed JSON": ('{"vertices": [[0, 0], [1, 0], [0, 1]', "part file", "JSON"),
    # these two used to escape as a bare ValueError / an OverflowError traceback
    "cg not numbers": ({"vertices": [[0, 0], [1, 0], [0, 1]], "cg": [0.2, "a"]}, "part.cg",
                       "a finite point"),
    "coordinates beyond double range": ({"vertices": [[0, 0], [1e308, 0], [0, 1e308]]},
                                        "part.vertices", "coordinates within"),
}


@pytest.mark.parametrize("case", sorted(BAD))
@pytest.mark.parametrize("command", ["mu-crit", "motions"])
def test_bad_part_files_exit_2_with_one_line(tmp_path, capsys, case, command):
    doc, field, expected = BAD[case]
    path = _part_file(tmp_path, doc)
    extra = [] if command == "mu-crit" else ["--edge", "0", "--tilt", "0.1", "--mu", "0.3"]
    code, out, err = _run(capsys, command, path, *extra, "--json")
    assert code == 2 and out == ""
    assert len(err.strip().splitlines()) == 1 and field in err and expected in err
    with pytest.raises(InputError) as exc:
        load_part(path)
    assert err.strip().endswith(str(exc.value))  # the API's message, verbatim


@pytest.mark.parametrize("argv,field", [
    (["mu-crit", "no-such-part"], "part: got 'no-such-part'"),
    (["mu-crit", "rectangle-3x2", "--mu", "-1"], "mu: got '-1'"),
    (["mu-crit", "rectangle-3x2", "--mu", "x"], "mu: got 'x'"),
    (["motions", "square", "--edge", "4", "--tilt", "0", "--mu", "0.3"], "edge: got 4"),
    (["motions", "square", "--edge", "0", "--tilt", "0", "--mu", "-0.2"], "mu: got -0.2"),
    (["motions", "square", "--edge", "0", "--tilt", "zz", "--mu", "0.2"], "tilt: got 'zz'"),
    (["motions", "square", "--tilt", "0", "--mu", "0.2"], "--edge"),
])
def test_bad_arguments_exit_2_with_one_line(capsys, argv, field):
    code, out, err = _run(capsys, *argv, "--json")
    assert code == 2 and out == ""
    assert len(err.strip().splitlines()) == 1 and field in err


def test_console_entry_point_subprocess():
    env = dict(os.environ, PYTHONPATH=ROOT)
    p = subprocess.run([sys.executable, "-m", "quasistatic", "mu-crit", "rectangle-3x2", "--mu",
                        "-1", "--json"], capture_output=True, text=True, env=env, cwd=ROOT)
    assert p.returncode == 2 and p.stdout == ""
    assert p.stderr.strip().splitlines() == [
        "quasistatic: error: mu: got '-1', expected a friction coefficient >= 0"]
