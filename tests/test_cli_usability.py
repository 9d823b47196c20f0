"""What a new user meets: missing extras, --version, built-in parts, file errors, the
"parameters" of every JSON document, CSV tables, warnings, help texts, report wording, progress."""

import csv
import io
import json
import math
import sys
from importlib.metadata import version
from pathlib import Path

import pytest

from fscells.cli import main as fscells_main
from quasistatic import BUILTIN_PARTS, MissingExtraError, builtin_part, require
from quasistatic.cli import main as quasistatic_main
from quasistatic.progress import PROGRESS_ENV, progress, progress_enabled

ROOT = Path(__file__).resolve().parent.parent


def run(main, argv, capsys):
    try:
        code = main(argv)
    except SystemExit as exc:  # --version, --help
        code = exc.code
    out = capsys.readouterr()
    return code, out.out, out.err


@pytest.fixture
def no_matplotlib(monkeypatch):
    """Simulate an installation without the [plot] extra: importing matplotlib fails."""
    for name in list(sys.modules):
        if name == "matplotlib" or name.startswith("matplotlib."):
            monkeypatch.delitem(sys.modules, name)
    monkeypatch.setitem(sys.modules, "matplotlib", None)  # import -> ModuleNotFoundError


# ---------------------------------------------------------------------- optional extras
@pytest.mark.parametrize("main, argv", [
    (quasistatic_main, ["plan", "rectangle-3x2", "--start", "0:left", "--goal", "3:any"]),
    (quasistatic_main, ["graph", "triangle"]),
    (fscells_main, ["forceflow", "--object", "sphere", "--grid", "3"]),
])
def test_plot_without_matplotlib_is_one_line_naming_the_extra(main, argv, no_matplotlib,
                                                              tmp_path, capsys):
    target = tmp_path / "p.png"
    code, out, err = run(main, [*argv, "--plot", str(target)], capsys)
    assert code == 2 and out == ""
    assert len(err.strip().splitlines()) == 1, err
    assert "pip install '.[plot]'" in err and "matplotlib" in err and "Traceback" not in err
    assert not target.exists()


#: Every command with ``--plot FILE``, as a user runs it (the file name is appended).
PLOT_COMMANDS = [
    (quasistatic_main, ["plan", "rectangle-3x2", "--start", "0:left", "--goal", "3:any"]),
    (quasistatic_main, ["graph", "triangle"]),
    (quasistatic_main, ["home", "rectangle-3x2"]),
    (quasistatic_main, ["robustness", "rectangle-3x2", "--start", "0:left", "--goal", "3:left",
                        "--trials", "2", "--calibration-rms", "0", "--workers", "0"]),
    (fscells_main, ["forceflow", "--object", "sphere", "--grid", "3"]),
    (fscells_main, ["plan", "rectangle-3x2", "--start", "0:left", "--goal", "3:any",
                    "--mu", "0.3"]),
    (fscells_main, ["home", "rectangle-3x2", "--mu", "0.3"]),
    (fscells_main, ["graph", "triangle", "--mu", "0.3"]),
]


@pytest.mark.parametrize("main, argv", PLOT_COMMANDS)
@pytest.mark.parametrize("name", ["p.txt", "p.foo", ""])
def test_plot_to_a_file_matplotlib_cannot_write_is_one_line(main, argv, name, tmp_path, capsys):
    target = str(tmp_path / name) if name else ""
    code, out, err = run(main, [*argv, "--plot", target], capsys)
    assert code == 2 and out == ""
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err, err
    assert "--plot" in err and repr(target) in err
    if name:
        assert "image format" in err and ".png" in err
    assert list(tmp_path.iterdir()) == []  # nothing written
    if main is quasistatic_main or argv[0] != "forceflow":
        # checked before the part is even read (so before any work): with a part that does not
        # exist, the --plot error still comes first
        bad = [a if a not in ("rectangle-3x2", "triangle") else "no-such-part" for a in argv]
        code, out, err2 = run(main, [*bad, "--plot", target], capsys)
        assert code == 2 and err2 == err


def test_figure_format_reads_the_last_path_component():
    from quasistatic.files import figure_format

    assert figure_format("a/b.PDF") == "pdf"
    assert figure_format("runs.v2/figure") == "png"  # a dot in a directory name is no format
    assert figure_format("figure") == "png"


def test_plot_api_without_matplotlib_raises_missing_extra(no_matplotlib, tmp_path):
    from quasistatic import transition_graph
    from quasistatic.palms.plot import plot_graph

    g = transition_graph(builtin_part("triangle"))
    with pytest.raises(MissingExtraError) as info:
        plot_graph(g, str(tmp_path / "g.png"))
    assert (info.value.module, info.value.extra) == ("matplotlib", "plot")


def test_require_returns_the_module_or_names_the_extra():
    assert require("math", "plot") is math
    with pytest.raises(MissingExtraError, match=r"pip install '\.\[sim\]'"):
        require("no_such_module_for_this_test", "sim", "simulate")


# ---------------------------------------------------------------------- --version, parts
@pytest.mark.parametrize("main, prog", [(quasistatic_main, "quasistatic"),
                                        (fscells_main, "fscells")])
def test_version(main, prog, capsys):
    code, out, _ = run(main, ["--version"], capsys)
    assert code == 0
    assert out.strip() == f"{prog} {version('quasistatic-manipulation')}"


def test_parts_lists_every_builtin_part_with_cg_and_rho(capsys):
    code, out, _ = run(quasistatic_main, ["parts", "--json"], capsys)
    assert code == 0
    doc = json.loads(out)
    assert [p["name"] for p in doc["parts"]] == list(BUILTIN_PARTS)
    for p in doc["parts"]:
        ref = builtin_part(p["name"])
        assert p["cg"] == pytest.approx(ref.cg.tolist())
        assert p["radius_of_gyration"] == pytest.approx(ref.radius_of_gyration)
        assert p["stable_edges"] == list(ref.stable_edges)
    # the two CLIs list the same parts, and the text names each of them
    _, text, _ = run(quasistatic_main, ["parts"], capsys)
    _, text2, _ = run(fscells_main, ["parts"], capsys)
    assert text == text2 and all(name in text for name in BUILTIN_PARTS)


def test_missing_part_file_says_no_such_file(tmp_path, capsys):
    missing = str(tmp_path / "nope.json")
    code, out, err = run(quasistatic_main, ["mu-crit", missing], capsys)
    assert code == 2 and out == "" and len(err.strip().splitlines()) == 1
    assert "no such file" in err and missing in err and "quasistatic parts" in err
    code, _, err = run(quasistatic_main, ["mu-crit", str(tmp_path)], capsys)
    assert code == 2 and "not a file" in err


# ---------------------------------------------------------------------- "parameters"
def test_part_file_defaults_are_echoed_resolved(tmp_path, capsys):
    """A part file without cg/rho: the JSON shows the centroid and the uniform-lamina rho."""
    f = tmp_path / "rect.json"
    f.write_text(json.dumps({"name": "r", "vertices": [[0, 0], [4, 0], [4, 2], [0, 2]]}))
    code, out, _ = run(quasistatic_main, ["mu-crit", str(f), "--mu", "0.5", "--json"], capsys)
    assert code == 0
    part = json.loads(out)["parameters"]["part"]
    assert part == {"name": "r", "source": str(f), "cg": [2.0, 1.0],
                    "radius_of_gyration": pytest.approx(math.sqrt((16 + 4) / 12))}


@pytest.mark.parametrize("main, argv", [
    (quasistatic_main, ["mu-crit", "square", "--mu", "0.5"]),
    (quasistatic_main, ["motions", "square", "--edge", "0", "--tilt", "0.1", "--mu", "0.5"]),
    (quasistatic_main, ["tilt", "square", "--edge", "0", "--palm", "left", "--opening", "1.5"]),
    (quasistatic_main, ["graph", "square", "--mu", "0.5"]),
    (quasistatic_main, ["plan", "square", "--start", "0:left", "--goal", "1:any"]),
    (quasistatic_main, ["parts"]),
    (fscells_main, ["example", "block-finger"]),
    (fscells_main, ["forceflow", "--object", "sphere", "--grid", "3"]),
])
def test_every_json_document_has_parameters(main, argv, capsys):
    code, out, _ = run(main, [*argv, "--json"], capsys)
    assert code == 0
    doc = json.loads(out)
    assert isinstance(doc["parameters"], dict)
    if "part" in doc["parameters"]:
        assert set(doc["parameters"]["part"]) == {"name", "source", "cg", "radius_of_gyration"}


# ---------------------------------------------------------------------- CSV
def _csv(text):
    return list(csv.DictReader(io.StringIO(text)))


def test_mu_crit_csv_matches_the_json(capsys):
    _, out, _ = run(quasistatic_main, ["mu-crit", "rectangle-3x2", "--mu", "0.9", "--json"],
                    capsys)
    doc = json.loads(out)
    _, out, _ = run(quasistatic_main, ["mu-crit", "rectangle-3x2", "--mu", "0.9", "--csv"],
                    capsys)
    rows = _csv(out)
    assert len(rows) == 2 * len(doc["edges"])
    for row in rows:
        e = doc["edges"][int(row["edge"])]
        assert float(row["mu_crit"]) == e["mu_crit"][row["palm"]]
        assert row["mu=0.9"] == e["behavior"]["0.9"][row["palm"]]


def test_sweep_and_forceflow_csv_match_the_json(capsys):
    argv = ["example", "block-finger", "--sweep", "x=0.25:1:0.25"]
    _, out, _ = run(fscells_main, [*argv, "--json"], capsys)
    docs = json.loads(out)
    _, out, _ = run(fscells_main, [*argv, "--csv"], capsys)
    rows = _csv(out)
    assert [float(r["x"]) for r in rows] == [d["parameters"]["x"] for d in docs]
    assert [r["first_order_stable"] == "True" for r in rows] == [
        d["first_order_stable"] for d in docs]
    argv = ["forceflow", "--object", "sphere", "--grid", "3"]
    _, out, _ = run(fscells_main, [*argv, "--json"], capsys)
    points = json.loads(out)["points"]
    _, out, _ = run(fscells_main, [*argv, "--csv"], capsys)
    rows = _csv(out)
    assert [[float(r[a]) for a in "xyz"] for r in rows] == [p["position"] for p in points]
    assert [int(r["flow_y"]) for r in rows] == [p["flow"]["y"] for p in points]


def test_json_and_csv_exclude_each_other(capsys):
    code, _, err = run(quasistatic_main, ["mu-crit", "square", "--json", "--csv"], capsys)
    assert code == 2 and "not allowed" in err


# ---------------------------------------------------------------------- warnings, help
def test_angle_outside_two_pi_warns_once(capsys):
    code, out, err = run(quasistatic_main, ["motions", "rectangle-3x2", "--edge", "1",
                                            "--tilt", "45", "--mu", "0.9"], capsys)
    assert code == 0 and "feasible" in out
    assert len(err.strip().splitlines()) == 1 and "warning: --tilt 45" in err
    assert "0.785398 rad" in err  # what 45 degrees would have been
    code, _, err = run(quasistatic_main, ["motions", "rectangle-3x2", "--edge", "1",
                                          "--tilt", "-6.2", "--mu", "0.9"], capsys)
    assert code == 0 and err == ""  # within [-2 pi, 2 pi]: no warning


def test_warnings_belong_to_their_command_and_threads_keep_their_own(monkeypatch):
    from concurrent.futures import ThreadPoolExecutor

    from quasistatic.cli import framework

    framework.warn_angle("--tilt", "45")  # outside a command: nothing to attach it to
    assert framework._WARNINGS.get() is None
    written: list[str] = []
    monkeypatch.setattr(framework, "_write", lambda stream, text: written.append(text))

    def motions(tilt: str) -> int:
        return quasistatic_main(["motions", "rectangle-3x2", "--edge", "1", "--tilt", tilt,
                                 "--mu", "0.9"])

    with ThreadPoolExecutor(max_workers=2) as pool:
        codes = list(pool.map(motions, ["45", "0.1"] * 4))
    assert codes == [0] * 8
    # one warning per command run with --tilt 45, none from the others: no list is shared
    warnings = [t for t in written if t.startswith("warning:")]
    assert len(warnings) == 4 and all(w.startswith("warning: --tilt 45 ") for w in warnings)
    assert framework._WARNINGS.get() is None


@pytest.mark.parametrize("main, argv, option", [
    (quasistatic_main, ["tilt", "square", "--edge", "0", "--palm", "left", "--opening", "90"],
     "--opening"),
    (quasistatic_main, ["graph", "triangle", "--min-opening", "30"], "--min-opening"),
    (quasistatic_main, ["home", "triangle", "--min-opening", "30", "--json"], "--min-opening"),
    (fscells_main, ["plan", "rectangle-3x2", "--start", "0:left", "--goal", "3:any", "--mu",
                    "0.3", "--min-opening", "45"], "--min-opening"),
    (fscells_main, ["graph", "triangle", "--mu", "0.3", "--min-opening", "45"], "--min-opening"),
    (fscells_main, ["home", "triangle", "--mu", "0.3", "--min-opening", "45"], "--min-opening"),
])
def test_an_angle_in_degrees_that_is_refused_is_one_error_line_with_the_hint(main, argv, option,
                                                                            capsys):
    code, out, err = run(main, argv, capsys)
    assert code == 2 and out == ""
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err, err
    assert "error:" in err and "expected" in err  # the refusal names what was expected
    assert f"note: {option}" in err and "deg would be" in err  # and what degrees would mean


def test_forceflow_and_example_help_explain_every_option(capsys):
    _, out, _ = run(fscells_main, ["forceflow", "--help"], capsys)
    text = " ".join(out.split())
    for phrase in ("tsuzumi (an hourglass-shaped drum)", "top: the plane z = 0",
                   "exact (vectorized", "--R is an alias", "--r is an alias"):
        assert phrase in text, phrase
    _, out, _ = run(fscells_main, ["example", "--help"], capsys)
    text = " ".join(out.split())
    for phrase in ("block's left edge", "friction coefficient at all three contacts",
                   "block height", "block width", "block weight"):
        assert phrase in text, phrase


def test_one_wording_of_part_and_hinge(capsys):
    helps = []
    for cmd in ("mu-crit", "motions", "tilt", "graph", "plan"):
        _, out, _ = run(quasistatic_main, [cmd, "--help"], capsys)
        helps.append(" ".join(out.split()))
    assert all("a built-in part name ('quasistatic parts' lists them) or a part file (JSON)"
               in h for h in helps)
    assert not any("over the hinge" in h for h in helps)


# ---------------------------------------------------------------------- report wording
def test_round_off_force_is_reported_as_zero(capsys):
    code, out, _ = run(fscells_main, ["example", "block-finger", "--x", "1.0", "--json"], capsys)
    doc = json.loads(out)
    assert doc["contact_forces"][1] == 0.0  # palm-right: exactly 0 at x = 1 (eq. (43))
    assert any("palm-right: c_n = 0 (within the round-off tolerance" in r for r in doc["reasons"])
    assert not any("e-16" in r for r in doc["reasons"])


def test_too_few_constraints_report_is_not_a_joint_count(tmp_path, capsys):
    """A breaking finger leaves 2 constraints for 3 freedoms: (24) says why, the class is none."""
    path = tmp_path / "bf.json"
    assert fscells_main(["example", "block-finger", "--export", str(path)]) == 0
    doc = json.loads(path.read_text())
    doc["contacts"][2]["interaction"] = "breaking"
    path.write_text(json.dumps(doc))
    capsys.readouterr()
    code, out, _ = run(fscells_main, ["check", str(path)], capsys)
    assert code == 0
    assert "cell class:    none (2 contact constraints < 3 object degrees of freedom)" in out
    assert "(24) undefined: 2 contact constraints cannot fix the object's 3" in out
    assert "exactly 0 effort-controlled" not in out and "active" not in out


# ---------------------------------------------------------------------- progress
def test_progress_is_off_unless_stderr_is_a_terminal(monkeypatch, capsys):
    monkeypatch.delenv(PROGRESS_ENV, raising=False)
    values = [1, 2, 3]
    assert not progress_enabled()  # pytest's captured stderr is not a terminal
    assert progress(values) is values
    monkeypatch.setenv(PROGRESS_ENV, "1")
    assert list(progress(values, desc="demo")) == values
    assert "demo" in capsys.readouterr().err  # the bar went to stderr


def test_sweep_progress_keeps_stdout_clean(monkeypatch, capsys):
    monkeypatch.setenv(PROGRESS_ENV, "1")
    code, out, err = run(fscells_main, ["example", "block-finger", "--sweep", "x=0.5:1:0.5",
                                        "--json"], capsys)
    assert code == 0 and len(json.loads(out)) == 2
    assert "block-finger sweep over x" in err


def test_every_example_script_has_quick_and_ci_runs_it():
    ci = (ROOT / ".ci" / "run").read_text(encoding="utf-8")
    assert "examples/*.py" in ci and "--quick" in ci
    for script in sorted((ROOT / "examples").glob("*.py")):
        assert '"--quick"' in script.read_text(encoding="utf-8"), script.name
