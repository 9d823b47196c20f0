"""Hostile input to both CLIs and the Python API: one stderr line and exit 2, never a traceback.

Each row of :data:`CLI_CASES` is a command line and its expected result: exit status 2 and a
regular expression that the single stderr line must match (it names the field or the limit).
Rows run in-process through ``quasistatic.cli.main`` / ``fscells.cli.main``. ``{d}`` in an
argument is the directory of hostile files made by the ``hostile`` fixture. The other tests
check the answers that used to be wrong (special files replaced by ``--export``, a planned
velocity's magnitude changing ``fscells check``, huge friction coefficients) against known
answers, and :data:`API_CASES` checks that the Python API raises ``InputError`` (never
``OverflowError``, ``TypeError`` or ``AttributeError``) for the same inputs.
"""

from __future__ import annotations

import copy
import json
import math
import os
import stat

import numpy as np
import pytest

from fscells import ContactSystem, analyze, block_finger_system, force_flow
from fscells.cli import main as fscells_main
from fscells.example import SWEEP_MAX_POINTS, block_finger_report, block_finger_sweep, parse_sweep
from fscells.grasp.forceflow import MAX_CONE_EDGES, MAX_GRID, _grid, _hand_options
from fscells.system import MAX_CONTACTS, MAX_JOINTS
from quasistatic import (
    InputError,
    Part,
    builtin_part,
    feasible_motions,
    load_part,
    mu_crit_table,
    tilt_outcome,
    transition_graph,
)
from quasistatic.cli import main as quasistatic_main
from quasistatic.files import MAX_INPUT_BYTES
from quasistatic.motions import MAX_MU
from quasistatic.palms import plan
from quasistatic.palms.graph import MAX_GRAPH_EDGES
from quasistatic.part import MAX_VERTICES

BIG = 10**400  # no double holds it
RECT = [[0, 0], [3, 0], [3, 2], [0, 2]]


def _regular(n: int) -> list[list[float]]:
    return [[math.cos(2 * math.pi * k / n), math.sin(2 * math.pi * k / n)] for k in range(n)]


def _system_doc() -> dict:
    return block_finger_system().to_dict()


def _mutated(mutate) -> dict:
    doc = copy.deepcopy(_system_doc())
    mutate(doc)
    return doc


#: name -> document of a system file (written as {d}/system-NAME.json)
SYSTEM_FILES = {
    "no-format": _mutated(lambda d: d.pop("format")),
    "no-version": _mutated(lambda d: d.pop("version")),
    "no-joints": _mutated(lambda d: d.pop("joints")),
    "no-g_obj": _mutated(lambda d: d.pop("g_obj")),
    "no-interaction": _mutated(lambda d: d["contacts"][0].pop("interaction")),
    "no-name": _mutated(lambda d: d["contacts"][1].pop("name")),
    "no-mode": _mutated(lambda d: d["joints"][0].pop("mode")),
    "version-true": _mutated(lambda d: d.update(version=True)),
    "version-float": _mutated(lambda d: d.update(version=1.0)),
    "dimension-float": _mutated(lambda d: d.update(dimension=2.0)),
    "w_n-string": _mutated(lambda d: d["contacts"][0].update(w_n=["0", 1, 0.5])),
    "w_n-bool": _mutated(lambda d: d["contacts"][0].update(w_n=[0, True, 0.5])),
    "j_n-bool": _mutated(lambda d: d["contacts"][2].update(j_n={"finger": True})),
    "g_obj-string": _mutated(lambda d: d.update(g_obj=[0, "-1", -1.5])),
    "point-bool": _mutated(lambda d: d["contacts"][0].update(point=[True, 0])),
    "mu-string": _mutated(lambda d: d["contacts"][0].update(mu="0.5")),
    "velocity-string": _mutated(lambda d: d["joints"][0].update(velocity="-1")),
    "g_obj-1e308": _mutated(lambda d: d.update(g_obj=[0, -1e308, -1.5])),
    "w_t-1e300": _mutated(lambda d: d["contacts"][1].update(w_t=[1e300, 0, 0])),
    "velocity-1e300": _mutated(lambda d: d["joints"][0].update(velocity=-1e300)),
    "contacts-65": _mutated(lambda d: d.update(contacts=[
        {**d["contacts"][0], "name": f"c{k}"} for k in range(MAX_CONTACTS + 1)])),
    "joints-17": _mutated(lambda d: d.update(joints=[
        {"name": f"j{k}", "mode": "position", "velocity": 1.0} for k in range(MAX_JOINTS + 1)])),
}


def _left_handed_3d() -> dict:
    """A 3D system whose third contact has o = -(n x t)."""
    doc = {"format": "fscells-system", "version": 1, "dimension": 3, "joints": [],
           "contacts": [], "g_obj": [0, 0, -1, 0, 0, 0]}
    n, t = [0, 0, 1], [1, 0, 0]
    o = list(np.cross(n, t) * -1.0)
    doc["contacts"].append({"name": "c0", "interaction": "sliding", "mu": 0.0,
                            "point": [0, 0, 0], "n": n, "t": t, "o": o})
    return doc


@pytest.fixture(scope="module")
def hostile(tmp_path_factory):
    d = tmp_path_factory.mktemp("hostile")

    def put(name: str, text: str | bytes) -> None:
        mode = "wb" if isinstance(text, bytes) else "w"
        with open(d / name, mode) as fh:
            fh.write(text)

    put("v1001.json", json.dumps({"vertices": _regular(MAX_VERTICES + 1)}))
    put("v10000.json", json.dumps({"vertices": _regular(10_000)}))
    put("gon65.json", json.dumps({"vertices": _regular(MAX_GRAPH_EDGES + 1)}))
    put("nested.json", "[" * 100_000 + "]" * 100_000)
    put("nested-vertices.json", '{"vertices": ' + "[" * 50 + "]" * 50 + "}")
    put("bigint.json", '{"vertices": [[0, 0], [1' + "0" * 400 + ", 0], [0, 1]]}")
    put("vertex-string.json", json.dumps({"vertices": [[0, 0], ["3", 0], [3, 2], [0, 2]]}))
    put("vertex-bool.json", json.dumps({"vertices": [[0, 0], [3, 0], [3, True], [0, 2]]}))
    put("cg-bool.json", json.dumps({"vertices": RECT, "cg": [1.5, True]}))
    put("rho-tiny.json", json.dumps({"vertices": RECT, "radius_of_gyration": 1e-20}))
    put("surrogate.json", json.dumps({"vertices": RECT, "name": "\udcff"}))
    put("utf16.json", json.dumps({"vertices": RECT}).encode("utf-16"))
    put("latin1.json", json.dumps({"vertices": RECT, "name": "caf\u00e9"},
                                  ensure_ascii=False).encode("latin-1"))
    put("huge.json", " " * (MAX_INPUT_BYTES + 1))
    put("left-handed.json", json.dumps(_left_handed_3d()))
    for name, doc in SYSTEM_FILES.items():
        put(f"system-{name}.json", json.dumps(doc))
    os.mkfifo(d / "fifo")
    os.mkdir(d / "dir")
    return d


# (program, argv, regex the one stderr line matches); every row exits with status 2
CLI_CASES = [
    # output paths: checked before the work
    ("q", "graph rectangle-3x2 --plot", "", r"--plot: got '', expected a non-empty file path"),
    ("q", "plan rectangle-3x2 --start 0:left --goal 1:any --plot", "", r"--plot: got ''"),
    ("f", "forceflow --object sphere --grid 3 --plot", "", r"--plot: got ''"),
    ("f", "example block-finger --export", "", r"--export: got ''"),
    ("q", "graph rectangle-3x2 --plot", "{d}/dir", r"it is a directory"),
    ("f", "example block-finger --export", "{d}/dir", r"it is a directory"),
    ("f", "example block-finger --export", "{d}/fifo", r"it is a special file"),
    ("q", "graph rectangle-3x2 --plot", "{d}/no-such-dir/g.png", r"existing directory"),
    ("q", "graph rectangle-3x2 --plot", "{d}/" + "n" * 300 + ".png", r"File name too long"),
    ("f", "example block-finger --export", "/proc/no-such-file.json",
     r"--export: got '/proc/no-such-file.json', expected a writable file path"),
    # input files
    ("f", "check", "{d}/fifo", r"SYSTEM.json: .*a regular file"),
    ("f", "check", "{d}/dir", r"SYSTEM.json: .*a regular file"),
    ("f", "check", "{d}/huge.json", rf"at most {MAX_INPUT_BYTES} bytes"),
    ("f", "check", "{d}/nested.json", r"nested.json: got 'JSON nested too deeply'"),
    ("f", "check", "{d}/utf16.json", r"utf16.json: .*not UTF-8.*UTF-8 text file"),
    ("q", "mu-crit", "{d}/latin1.json", r"latin1.json: .*0xe9\) is not UTF-8"),
    ("q", "mu-crit", "{d}/huge.json", r"part file: .*at most \d+ bytes"),
    ("q", "mu-crit", "{d}/nested.json", r"nested too deeply"),
    ("q", "mu-crit", "{d}/nested-vertices.json", r"part.vertices: got 'lists nested deeper"),
    ("q", "mu-crit", "{d}/bigint.json", r"part.vertices: .*an integer too large for a double"),
    ("q", "mu-crit", "{d}/vertex-string.json", r"part.vertices: .*a string is not a number"),
    ("q", "mu-crit", "{d}/vertex-bool.json", r"part.vertices: .*a boolean is not a number"),
    ("q", "mu-crit", "{d}/cg-bool.json", r"part.cg: .*a boolean is not a number"),
    ("q", "motions", "{d}/rho-tiny.json --edge 1 --tilt 0.8 --mu 0.9",
     r"part.radius_of_gyration: got 1e-20, .*MIN_RADIUS_RATIO"),
    # size limits
    ("q", "mu-crit", "{d}/v1001.json", rf"got '{MAX_VERTICES + 1} vertices'.*MAX_VERTICES"),
    ("q", "mu-crit", "{d}/v10000.json", r"at most 1000 vertices \(MAX_VERTICES\)"),
    ("q", "graph", "{d}/gon65.json", rf"65 hull edges.*at most {MAX_GRAPH_EDGES}.*MAX_GRAPH_EDGES"),
    ("q", "plan", "{d}/gon65.json --start 0:left --goal 1:any", r"MAX_GRAPH_EDGES"),
    ("f", "home", "{d}/gon65.json --mu 0.5", r"MAX_GRAPH_EDGES"),
    ("f", "home rectangle-3x2 --mu", "-0.5", r"mu: got -0.5, .*friction coefficient >= 0"),
    ("f", "home rectangle-3x2 --mu", "nan", r"mu: got nan"),
    ("f", "home", "rectangle-3x2", r"required: --mu"),
    ("f", "home no-such-part --mu", "0.5", r"part: got 'no-such-part'"),
    ("f", "home rectangle-3x2 --mu 0.5 --goal", "9:left", r"goal: got '9:left', .*\[0, 3\]"),
    ("f", "home rectangle-3x2 --mu 0.5 --goal", "0:middle", r"goal: got '0:middle'"),
    ("f", "home rectangle-3x2 --mu 0.5 --min-opening", "4", r"--min-opening: got 4.0"),
    ("f", "example block-finger --sweep", "x=-1e308:1e308:1e308", r"SWEEP_MAX_POINTS"),
    ("f", "example block-finger --sweep", "x=0:1:1e-9", rf"at most {SWEEP_MAX_POINTS} points"),
    ("f", "forceflow --object sphere --grid", "100001", rf"at most {MAX_GRID} .*MAX_GRID"),
    ("f", "forceflow --object sphere --grid", str(MAX_GRID + 2), r"MAX_GRID"),
    ("f", "forceflow --object sphere --grid 3 --edges", "1000000", r"MAX_CONE_EDGES"),
    ("f", "forceflow --object sphere --grid 3 --edges", str(MAX_CONE_EDGES + 1), r"edges: got 65"),
    ("q", "motions rectangle-3x2 --edge 1 --tilt 0.8 --mu", "1e15", r"mu: .*MAX_MU"),
    ("q", "motions rectangle-3x2 --edge 1 --tilt 0.8 --mu", "1e10", r"mu: .*MAX_MU"),
    # numbers on the command line
    ("f", "example block-finger --mu", "-inf", r"mu: got -inf"),
    ("q", "motions rectangle-3x2 --edge 1 --tilt 0.8 --mu", "-inf", r"mu: got -inf"),
    ("q", "motions rectangle-3x2 --edge 1 --mu 0.9 --tilt", "-1e400",
     r"tilt: got -inf, expected a finite angle"),
    ("f", "forceflow --object sphere --grid 3 --R", "1e400", r"R: got inf"),
    ("f", "example block-finger --mg", "1e308", r"mg: got 1e\+308, .*magnitude at most 1e\+50"),
    ("f", "forceflow --object sphere --grid 3 --torques 1e308 1 1 1 1", "1", r"torques: .*1e\+70"),
    # malformed system files
    ("f", "check", "{d}/system-no-format.json", r"format: got None, .*'format'"),
    ("f", "check", "{d}/system-no-version.json", r"version: .*required"),
    ("f", "check", "{d}/system-no-joints.json", r"joints: .*required"),
    ("f", "check", "{d}/system-no-g_obj.json", r"g_obj: .*required"),
    ("f", "check", "{d}/system-no-interaction.json", r"contacts\[0\]\.interaction: .*required"),
    ("f", "check", "{d}/system-no-name.json", r"contacts\[1\]\.name: .*required"),
    ("f", "check", "{d}/system-no-mode.json", r"joints\[0\]\.mode: .*required"),
    ("f", "check", "{d}/system-version-true.json", r"version: got True, expected 1"),
    ("f", "check", "{d}/system-version-float.json", r"version: got 1.0, expected 1"),
    ("f", "check", "{d}/system-dimension-float.json", r"dimension: got 2.0, expected 2"),
    ("f", "check", "{d}/system-w_n-string.json", r"w_n: .*a string is not a number"),
    ("f", "check", "{d}/system-w_n-bool.json", r"w_n: .*a boolean is not a number"),
    ("f", "check", "{d}/system-j_n-bool.json", r"j_n\.finger: got True"),
    ("f", "check", "{d}/system-g_obj-string.json", r"g_obj: .*a string is not a number"),
    ("f", "check", "{d}/system-point-bool.json", r"point: .*a boolean is not a number"),
    ("f", "check", "{d}/system-mu-string.json", r"mu: got '0.5'"),
    ("f", "check", "{d}/system-velocity-string.json", r"velocity: got '-1'"),
    ("f", "check", "{d}/system-g_obj-1e308.json", r"g_obj: .*magnitudes at most 1e\+50"),
    ("f", "check", "{d}/system-w_t-1e300.json", r"w_t: .*magnitudes at most 1e\+50"),
    ("f", "check", "{d}/system-velocity-1e300.json", r"velocity: .*magnitude at most 1e\+50"),
    ("f", "check", "{d}/left-handed.json", r"contacts\[c0\]\.o: .*right-handed frame"),
    ("f", "check", "{d}/system-contacts-65.json", r"contacts: got '65 contacts'.*MAX_CONTACTS"),
    ("f", "check", "{d}/system-joints-17.json", r"joints: got '17 joints'.*MAX_JOINTS"),
]


def _run(capsys, prog: str, argv: list[str]):
    main = quasistatic_main if prog == "q" else fscells_main
    code = main(argv)
    out, err = capsys.readouterr()
    return code, out, err


def _argv(head: str, arg: str, d) -> list[str]:
    argv = head.split()
    if arg == "":
        return argv + [""]
    return argv + [a.replace("{d}", str(d)) for a in arg.split(" ")]


@pytest.mark.parametrize("prog,head,arg,pattern", CLI_CASES,
                         ids=[f"{c[0]}-{c[1]}-{c[2][:40]}" for c in CLI_CASES])
def test_hostile_command_line_is_one_line_and_exit_2(capsys, hostile, prog, head, arg, pattern):
    code, out, err = _run(capsys, prog, _argv(head, arg, hostile))
    assert code == 2, err
    assert out == ""
    lines = err.splitlines()
    assert len(lines) == 1, err
    assert "Traceback" not in err
    assert __import__("re").search(pattern, lines[0]), lines[0]


# ------------------------------------------------------------------ special files stay special
def test_export_never_replaces_a_fifo_a_symlink_or_a_directory(capsys, tmp_path):
    target = tmp_path / "target.json"
    target.write_text("{}\n")
    link = tmp_path / "link.json"
    link.symlink_to(target)
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    for path in (link, fifo, tmp_path):
        code, _, err = _run(capsys, "f", ["example", "block-finger", "--export", str(path)])
        assert code == 2 and len(err.splitlines()) == 1
    assert link.is_symlink() and os.readlink(link) == str(target)
    assert target.read_text() == "{}\n"
    assert stat.S_ISFIFO(os.lstat(fifo).st_mode)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["fifo", "link.json", "target.json"]


def test_export_writes_a_new_path_and_replaces_a_regular_file(capsys, tmp_path):
    path = tmp_path / "bf.json"
    for _ in range(2):  # a new path, then the existing regular file
        code, _, err = _run(capsys, "f", ["example", "block-finger", "--export", str(path)])
        assert code == 0 and err == ""
        assert json.loads(path.read_text())["format"] == "fscells-system"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bf.json"]  # no temporary left


# ------------------------------------------------------------------ answers that were wrong
def test_lone_surrogate_in_a_part_name_is_escaped_in_text_output(capsys, hostile):
    code, out, err = _run(capsys, "q", ["graph", str(hostile / "surrogate.json")])
    assert code == 0 and err == ""
    assert out.startswith("transition graph of \\udcff")


def test_check_depends_only_on_the_sign_of_the_planned_velocity(capsys, tmp_path):
    """Eq. (4)-(5) are linear in the planned velocity: -1e-300, -7 and -1e49 give the report of
    the exported example (velocity -1), which at x = 0.5 is c_A = (1.75, 1.25, sqrt(5)) (the
    hand derivation of tests/test_fscells_cli.py)."""
    reports = []
    for v in (-1.0, -1e-300, -7.0, -1e49):
        doc = _system_doc()
        doc["joints"][0]["velocity"] = v
        path = tmp_path / "s.json"
        path.write_text(json.dumps(doc))
        code, out, err = _run(capsys, "f", ["check", str(path), "--json"])
        assert code == 0 and err == ""
        reports.append(json.loads(out))
    assert all(r == reports[0] for r in reports[1:])
    assert reports[0]["first_order_stable"] is True
    assert reports[0]["contact_forces"] == pytest.approx([1.75, 1.25, math.sqrt(5.0)])


#: Table 4.3 of the thesis: edge 1 of the 3 x 2 rectangle has mu_crit = 2/3, so on the palm tilted
#: by 0.8 rad (past arctan(2/3)) it rolls for every mu above 2/3, up to the limit MAX_MU.
@pytest.mark.parametrize("mu", [0.9, 1e3, MAX_MU])
def test_motions_roll_for_every_mu_up_to_the_limit(mu):
    r = feasible_motions(builtin_part("rectangle-3x2"), 1, 0.8, mu)
    assert [m.motion for m in r.feasible] == ["roll"]


def test_smallest_radius_of_gyration_still_gives_the_roll():
    rect = builtin_part("rectangle-3x2")
    p = Part.create(rect.vertices, radius_of_gyration=1.0001e-4 * rect.size)
    assert [m.motion for m in feasible_motions(p, 1, 0.8, 0.9).feasible] == ["roll"]


def test_regular_polygon_at_the_vertex_limit_keeps_every_hull_vertex():
    p = Part.create(_regular(MAX_VERTICES))
    assert len(p.hull_indices) == MAX_VERTICES and all(e.stable for e in p.edges)


def test_limits_admit_their_boundary_values():
    assert _grid(MAX_GRID) == MAX_GRID
    assert _hand_options({"edges": MAX_CONE_EDGES}) == {"edges": MAX_CONE_EDGES}
    name, values = parse_sweep(f"x=0:{SWEEP_MAX_POINTS - 1}:1")
    assert name == "x" and len(values) == SWEEP_MAX_POINTS and values[-1] == SWEEP_MAX_POINTS - 1


# ------------------------------------------------------------------ the Python API
R = builtin_part("rectangle-3x2")

API_CASES = [
    ("Part.create vertices 10**400", lambda: Part.create([[0, 0], [BIG, 0], [0, 1]]),
     "part.vertices"),
    ("Part.create vertices None", lambda: Part.create(None), "part.vertices"),
    ("Part.create cg 10**400", lambda: Part.create(RECT, cg=[BIG, 0]), "part.cg"),
    ("Part.create rho 10**400", lambda: Part.create(RECT, radius_of_gyration=BIG),
     "part.radius_of_gyration"),
    ("Part.create rho '1'", lambda: Part.create(RECT, radius_of_gyration="1"),
     "part.radius_of_gyration"),
    ("load_part None", lambda: load_part(None), "part"),
    ("load_part 10**400", lambda: load_part(BIG), "part"),
    ("feasible_motions part None", lambda: feasible_motions(None, 1, 0.8, 0.9), "part"),
    ("feasible_motions edge 10**400", lambda: feasible_motions(R, BIG, 0.8, 0.9), "edge"),
    ("feasible_motions tilt 10**400", lambda: feasible_motions(R, 1, BIG, 0.9), "tilt"),
    ("feasible_motions mu 10**400", lambda: feasible_motions(R, 1, 0.8, BIG), "mu"),
    ("feasible_motions mu None", lambda: feasible_motions(R, 1, 0.8, None), "mu"),
    ("tilt_outcome part None", lambda: tilt_outcome(None, 0, "left", 1.0), "part"),
    ("tilt_outcome opening 10**400", lambda: tilt_outcome(R, 0, "left", BIG), "opening"),
    ("tilt_outcome opening None", lambda: tilt_outcome(R, 0, "left", None), "opening"),
    ("tilt_outcome palm None", lambda: tilt_outcome(R, 0, None, 1.0), "palm"),
    ("transition_graph part None", lambda: transition_graph(None), "part"),
    ("transition_graph min_opening 10**400", lambda: transition_graph(R, min_opening=BIG),
     "min_opening"),
    ("transition_graph mu 10**400", lambda: transition_graph(R, mu=BIG), "mu"),
    ("plan part None", lambda: plan(None, "0:left", "1:any"), "part"),
    ("mu_crit_table mus 10**400", lambda: mu_crit_table(R, mus=[BIG]), "mu"),
    ("ContactSystem.from_dict None", lambda: ContactSystem.from_dict(None), "system"),
    ("ContactSystem.from_dict dimension 10**400",
     lambda: ContactSystem.from_dict({**_system_doc(), "dimension": BIG}), "dimension"),
    ("ContactSystem.from_dict mu 10**400",
     lambda: ContactSystem.from_dict(_mutated(lambda d: d["contacts"][0].update(mu=BIG))), "mu"),
    ("ContactSystem.from_dict velocity None",
     lambda: ContactSystem.from_dict(_mutated(lambda d: d["joints"][0].update(velocity=None))),
     "velocity"),
    ("analyze None", lambda: analyze(None), "system"),
    ("force_flow R 10**400", lambda: force_flow(R=BIG, grid=1), "R"),
    ("force_flow R None", lambda: force_flow(R=None, grid=1), "R"),
    ("force_flow grid 10**400", lambda: force_flow(grid=BIG), "grid"),
    ("force_flow grid None", lambda: force_flow(grid=None), "grid"),
    ("force_flow extent 10**400", lambda: force_flow(grid=1, extent=BIG), "extent"),
    ("force_flow edges None", lambda: force_flow(grid=1, hand={"edges": None}), "edges"),
    ("force_flow torques 10**400", lambda: force_flow(grid=1, hand={"torques": [BIG] * 6}),
     "torques"),
    ("force_flow alpha 10**400", lambda: force_flow(grid=1, hand={"alpha": BIG}), "alpha"),
    ("parse_sweep None", lambda: parse_sweep(None), "--sweep"),
    ("parse_sweep 10**400", lambda: parse_sweep(BIG), "--sweep"),
    ("block_finger_report x 10**400", lambda: block_finger_report(x=BIG), "x"),
    ("block_finger_sweep values None", lambda: block_finger_sweep("x", None), "values"),
    ("block_finger_sweep values [None]", lambda: block_finger_sweep("x", [None]), "values"),
]


@pytest.mark.parametrize("name,call,field", API_CASES, ids=[c[0] for c in API_CASES])
def test_hostile_api_call_raises_input_error_naming_the_field(name, call, field):
    with pytest.raises(InputError) as info:
        call()
    assert info.value.field.startswith(field) or field in info.value.field, str(info.value)
