"""``fscells forceflow``: the JSON contract, the text report, --plot, and bad input (exit 2)."""

import json

import pytest

from fscells.cli import main


def test_json_contract(capsys):
    assert main(["forceflow", "--object", "sphere", "--grid", "3", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert list(doc) == ["object", "view", "points", "transition_stable", "parameters"]
    assert doc["object"] == "sphere" and doc["view"] == "top" and len(doc["points"]) == 9
    # the resolved inputs: R, r, grid and extent (default R/2) among them
    prm = doc["parameters"]
    assert (prm["R"], prm["r"], prm["grid"], prm["extent"]) == (0.2, 0.2, 3, 0.1)
    p = doc["points"][0]
    assert list(p) == ["position", "flow", "min", "max"]
    assert set(p["flow"].values()) <= {-1, 0, 1}
    assert all(isinstance(v, float) for v in p["min"].values())
    assert doc["transition_stable"] is False


def test_side_view_tsuzumi_and_python_equivalence(capsys):
    from fscells import force_flow

    argv = ["forceflow", "--object", "tsuzumi", "--R", "0.2", "--r", "0.1", "--grid", "3",
            "--view", "side", "--json"]
    assert main(argv) == 0
    doc = json.loads(capsys.readouterr().out)
    ref = force_flow(object="tsuzumi", R=0.2, r=0.1, grid=3, view="side").to_dict()
    assert doc == json.loads(json.dumps(ref))
    # the descriptive option names are the same options as --R / --r
    assert main([{"--R": "--radius", "--r": "--waist-radius"}.get(a, a) for a in argv]) == 0
    assert json.loads(capsys.readouterr().out) == doc
    assert doc["view"] == "side" and doc["transition_stable"] is True


def test_cone_and_command_options(capsys):
    argv = ["forceflow", "--object", "tsuzumi", "--r", "0.2", "--grid", "3", "--edges", "4",
            "--torques", "2", "2", "1", "1", "1", "1", "--json"]
    assert main(argv) == 0
    doc = json.loads(capsys.readouterr().out)
    assert all(p["flow"]["y"] == 0 for p in doc["points"])  # the cylinder stays critical


def test_text_report(capsys):
    assert main(["forceflow", "--object", "tsuzumi", "--r", "0.1", "--grid", "3"]) == 0
    out = capsys.readouterr().out
    assert "z toward the palm" in out and "transition stable: yes" in out


def test_plot_file(tmp_path, capsys):
    pytest.importorskip("matplotlib")
    path = tmp_path / "ff.png"
    assert main(["forceflow", "--object", "sphere", "--grid", "3", "--plot", str(path)]) == 0
    assert path.read_bytes()[:4] == b"\x89PNG"
    missing = tmp_path / "no-such-dir" / "ff.png"
    assert main(["forceflow", "--object", "sphere", "--grid", "3", "--plot", str(missing)]) == 2
    assert len(capsys.readouterr().err.strip().splitlines()) == 1


@pytest.mark.parametrize(
    "extra,field",
    [
        (["--object", "sphere", "--R", "-0.2"], "R:"),
        (["--object", "sphere", "--R", "0"], "R:"),
        (["--object", "tsuzumi", "--r", "-0.1"], "r:"),
        (["--object", "tsuzumi", "--r", "0"], "r:"),
        (["--object", "sphere", "--grid", "4"], "grid"),
        (["--object", "sphere", "--grid", "0"], "grid"),
        (["--object", "sphere", "--grid", "many"], "--grid"),
        (["--object", "cube"], "--object"),
        (["--object", "sphere", "--view", "front"], "--view"),
        (["--object", "sphere", "--edges", "2"], "edges"),
        (["--object", "sphere", "--torques", "1", "2", "3"], "torques"),
        (["--object", "sphere", "--alpha", "-0.1"], "alpha"),
        (["--object", "sphere", "--R", "1e300"], "R:"),
        ([], "--object"),
    ],
)
def test_bad_input_exits_2_with_one_line(extra, field, capsys):
    assert main(["forceflow", *extra, "--json"]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in lines[0]
    assert field in lines[0]  # the line names the bad field
