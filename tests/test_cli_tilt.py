"""The ``quasistatic tilt`` command: JSON contract, text output, exit status 2 on bad input."""

from __future__ import annotations

import json
import math
import subprocess
import sys

import pytest

from quasistatic.cli import main


def run(argv, capsys):
    code = main(argv)
    out = capsys.readouterr()
    return code, out.out, out.err


def test_json_contract_keys_and_values(capsys):
    code, out, err = run(["tilt", "rectangle-3x2", "--edge", "0", "--palm", "left",
                          "--opening", "1.5", "--json"], capsys)
    assert code == 0 and err == ""
    doc = json.loads(out)
    params = doc.pop("parameters")
    assert (params["edge"], params["palm"], params["opening"]) == (0, "left", 1.5)
    assert doc == {"from": {"edge": 0, "palm": "left"}, "opening": 1.5, "tilt": "cw",
                   "to": {"edge": 1, "palm": "right"}, "sliding_transfer": False}


def test_sliding_transfer_flag(capsys):
    args = ["tilt", "square", "--edge", "0", "--palm", "right", "--opening", "3.0", "--json"]
    code, out, _ = run(args, capsys)
    assert code == 0
    assert json.loads(out)["to"] == {"edge": 0, "palm": "left"}
    assert json.loads(out)["sliding_transfer"] is True and json.loads(out)["tilt"] == "ccw"
    code, out, _ = run(args + ["--no-sliding-transfer"], capsys)
    doc = json.loads(out)
    assert code == 0 and doc["to"] == {"edge": 0, "palm": "right"}
    assert doc["sliding_transfer"] is False


def test_text_output(capsys):
    code, out, _ = run(["tilt", "square", "--edge", "0", "--palm", "left", "--opening",
                        str(math.pi / 2)], capsys)
    assert code == 0 and "edge 1 on the right palm" in out and "cw tilt" in out
    code, out, _ = run(["tilt", "square", "--edge", "0", "--palm", "left", "--opening",
                        repr(math.pi / 4)], capsys)
    assert code == 0 and "balanced" in out


def test_part_file(tmp_path, capsys):
    f = tmp_path / "part.json"
    f.write_text(json.dumps({"name": "rect", "vertices": [[0, 0], [3, 0], [3, 2], [0, 2]]}))
    code, out, _ = run(["tilt", str(f), "--edge", "0", "--palm", "left", "--opening", "0.5",
                        "--json"], capsys)
    assert code == 0 and json.loads(out)["to"] == {"edge": 2, "palm": "right"}


@pytest.mark.parametrize("args,names", [
    # the one line names the field, the value and what was expected
    (["--edge", "9", "--palm", "left", "--opening", "1"],       # out of range
     ("edge: got 9", "[0, 3]")),
    (["--edge", "x", "--palm", "left", "--opening", "1"],       # not an integer
     ("--edge", "'x'", "int")),
    (["--edge", "0", "--palm", "up", "--opening", "1"],         # bad palm
     ("--palm", "'up'", "'left', 'right'")),
    (["--edge", "0", "--palm", "left", "--opening", "0"],       # phi outside (0, pi]
     ("opening: got 0", "(0, pi]")),
    (["--edge", "0", "--palm", "left", "--opening", "3.5"], ("opening: got 3.5", "(0, pi]")),
    (["--edge", "0", "--palm", "left", "--opening", "nan"], ("opening: got nan", "(0, pi]")),
    (["--edge", "0", "--palm", "left"], ("--opening", "required")),  # missing opening
])
def test_bad_input_exit_2_one_line(args, names, capsys):
    code, out, err = run(["tilt", "rectangle-3x2", *args], capsys)
    assert code == 2 and out == ""
    assert len(err.strip().splitlines()) == 1
    for text in names:
        assert text in err, (text, err)


def test_unstable_start_edge_exit_2(tmp_path, capsys):
    f = tmp_path / "p.json"
    f.write_text(json.dumps({"vertices": [[0, 0], [1, 0], [2, 2]], "cg": [1.2, 0.6]}))
    code, _, err = run(["tilt", str(f), "--edge", "0", "--palm", "left", "--opening", "1"],
                       capsys)
    assert code == 2 and "stable" in err and len(err.strip().splitlines()) == 1


def test_console_entry_point_subprocess():
    r = subprocess.run([sys.executable, "-m", "quasistatic", "tilt", "hexagon", "--edge", "0",
                        "--palm", "left", "--opening", "2.0", "--json"],
                       capture_output=True, text=True, check=False)
    assert r.returncode == 0
    doc = json.loads(r.stdout)
    assert set(doc) == {"from", "opening", "tilt", "to", "sliding_transfer", "parameters"}
    # hexagon on edge 0: v1 - cg points at -60 degrees -> phi*_1 = 90 + 60 = 150 degrees; v2 - cg
    # at 0 degrees -> phi*_2 = 90 degrees; phi = 2.0 (~115 degrees) lies between: edge 1
    assert doc["to"] == {"edge": 1, "palm": "right"}
