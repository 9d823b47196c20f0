"""mu_crit (Ch. 4): the sympy derivation, Tables 4.1-4.3, the numeric sweep, symmetries.

Known answers: Table 4.3 of the thesis (rectangle 3:2: side a 1.5, side b 0.67 and the observed
slide/roll outcomes at mu = 0.2 and 0.9); the outcomes of Tables 4.1 and 4.2 from their printed
mu_crit values under "roll iff mu > mu_crit"; the hand derivation mu_crit = w / h; and an
independent numeric route (Reuleaux enumeration + LP feasibility, :func:`feasible_motions`) that
sweeps the palm tilt on seeded random polygons.
"""

import math

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from quasistatic import (
    MU_CRIT_TOL,
    InputError,
    Part,
    builtin_part,
    feasible_motions,
    frictionally_unstable,
    mu_crit,
    mu_crit_table,
)
from quasistatic.mu_crit import (
    _CACHE_MODULE,
    _LAMBDIFIED,
    behavior,
    derive,
    downhill_vertex,
    lambdified_source,
    mu_crit_arrays,
    mu_crit_function,
    roll_window_function,
)
from tests.polygons import random_polygon
from tests.thesis_tables import TABLE_4_1, TABLE_4_2

RECT = builtin_part("rectangle-3x2")

#: Distance (rad) kept from a predicted onset tilt, far above the LP's margin tolerance.
STEP = 2e-3


# ---------------------------------------------------------------- the paper's tables
def test_table_4_3_rectangle():
    """Table 4.3: side a mu_crit 1.5 (slide, slide), side b 0.67 (slide, roll), right palm."""
    table = mu_crit_table(RECT, mus=("0.2", "0.9"))
    a, b = table.edges[0], table.edges[1]  # a = the 3-wide side, b = the 2-high side
    assert a.mu_crit_right == pytest.approx(1.5) and round(b.mu_crit_right, 2) == 0.67
    assert [a.behavior[m]["right"] for m in ("0.2", "0.9")] == ["slide", "slide"]
    assert [b.behavior[m]["right"] for m in ("0.2", "0.9")] == ["slide", "roll"]
    # the rectangle is symmetric: both palms and opposite sides agree
    for e in table.edges:
        assert e.mu_crit_left == pytest.approx(e.mu_crit_right)
    assert table.edges[2].mu_crit_right == pytest.approx(1.5)


def test_builtin_regular_parts_hand_values():
    """mu_crit = w/h: square 0.5/0.5, triangle 0.5/(sqrt(3)/6), hexagon 0.5/(sqrt(3)/2)."""
    for name, expect in (("square", 1.0), ("triangle", math.sqrt(3)),
                         ("hexagon", 1 / math.sqrt(3))):
        part = builtin_part(name)
        for e in part.edges:
            for palm in ("left", "right"):
                assert mu_crit(part, e.index, palm) == pytest.approx(expect)


def test_tables_4_1_and_4_2_consistent_with_roll_iff_mu_above_mu_crit():
    """Table 4.1 ("House", right palm), Table 4.2 ("Pseudotriangle", both palms): the printed
    mu_crit and the outcomes observed at mu = 0.2 and 0.9 (tests/thesis_tables.py)."""
    rows = list(TABLE_4_1.values()) + [r for pair in TABLE_4_2.values() for r in pair]
    for mc, at02, at09 in rows:
        assert behavior(mc, 0.2) == at02
        assert behavior(mc, 0.9) == at09


# ---------------------------------------------------------------- the derivation
def test_symbolic_derivation():
    d = derive()
    w, h, rho, mu = (d.symbols[k] for k in ("w", "h", "rho", "mu"))
    assert sp.simplify(d.mu_crit - w / h) == 0
    assert sp.simplify(d.roll_onset_tan - w / h) == 0 and sp.simplify(d.slide_onset_tan - mu) == 0
    assert sp.simplify(d.slide_limit_mu - w / h) == 0
    assert sp.simplify(d.roll_onset_friction - w / h) == 0
    assert rho not in d.mu_crit.free_symbols  # independent of the radius of gyration
    # at mu = mu_crit the roll window closes: T_max = tan(tau_roll)
    assert sp.simplify(d.roll_max_tan.subs(mu, w / h) - w / h) == 0


def test_stored_lambdified_module_equals_the_derivation():
    """The numeric API evaluates the generated module; it must be the derivation's text."""
    import pathlib

    import quasistatic

    stored = pathlib.Path(quasistatic.__file__).with_name(_CACHE_MODULE).read_text("utf-8")
    assert stored == lambdified_source(), (
        "quasistatic/_mu_crit_lambdified.py is stale: run "
        "python -c 'from quasistatic.mu_crit import write_lambdified; write_lambdified()'"
    )


#: the generated functions and sympy's own lambdify evaluate the same rational expressions
#: (operations in possibly different order): a few ulps of round-off
LAMBDIFY_RTOL = 1e-12


def test_generated_functions_agree_with_sympy_lambdify_on_seeded_inputs():
    d = derive()
    rng = np.random.default_rng(12)
    funcs = {"mu_crit": mu_crit_function(), "roll_max_tan": roll_window_function()}
    for name, args, attr in _LAMBDIFIED:
        ref = sp.lambdify([d.symbols[a] for a in args], getattr(d, attr), "numpy")
        x = rng.uniform(0.1, 3.0, size=(len(args), 200))
        np.testing.assert_allclose(funcs[name](*x), ref(*x), rtol=LAMBDIFY_RTOL)


def test_roll_twist_matches_the_lp_witness():
    """The LP witness of the roll has the symbolic twist direction; omega(tau) changes sign."""
    d = derive()
    s = d.symbols
    omega = sp.lambdify((s["w"], s["h"], s["rho"], s["tau"]), d.roll_rate)
    e = RECT.edge(1)  # right palm: downhill = first vertex, w = foot
    rho = RECT.radius_of_gyration
    tau = 0.8
    res = feasible_motions(RECT, 1, tau, 0.9)
    (v,) = [v for v in res.verdicts if v.feasible]
    lam_free = v.twist / np.linalg.norm(v.twist)
    # the twist direction of a roll about D is (-h, w, rho) omega in the palm frame
    expected = np.array([-e.height, e.foot, rho]) / np.linalg.norm([-e.height, e.foot, rho])
    rot = np.array([e.direction, e.inward_normal])  # part frame -> palm frame
    got = np.r_[rot @ lam_free[:2], lam_free[2]]
    np.testing.assert_allclose(got, expected, atol=1e-6)
    assert omega(e.foot, e.height, rho, tau) > 0 > omega(e.foot, e.height, rho, 0.5)


# ---------------------------------------------------------------- numeric verification
def _onsets(part, e, palm):
    edge = part.edge(e)
    w = edge.foot if palm == "right" else edge.length - edge.foot
    return w, edge.height


def test_numeric_sweep_on_random_polygons():
    """Checked for every stable edge, both palms, mu below and above mu_crit, by tilting the palm
    from horizontal towards the downhill vertex (feasible_motions = enumeration + LP):

    * below mu_crit: up to arctan(mu) only sticking is feasible; just past it sliding downhill is
      feasible and rolling about the downhill vertex is not (sliding comes first);
    * above mu_crit: up to arctan(w/h) only sticking is feasible; just past it rolling about the
      downhill vertex is feasible and sliding is not (rolling comes first).
    """
    rng = np.random.default_rng(4242)
    checked = 0
    for _ in range(3):
        part = random_polygon(rng)
        for e in part.stable_edges:
            for palm in ("left", "right"):
                sign = 1.0 if palm == "right" else -1.0
                slide = "ll" if palm == "right" else "rr"
                roll = "fb" if palm == "right" else "bf"
                mc = mu_crit(part, e, palm)
                w, h = _onsets(part, e, palm)
                assert mc == pytest.approx(w / h)
                for mu, first in ((0.6 * mc, "slide"), (min(1.5 * mc, mc + 0.6), "roll")):
                    onset = math.atan(mu) if first == "slide" else math.atan(w / h)
                    if onset > math.pi / 2 - 0.1:
                        continue
                    for tilt in np.linspace(0.0, onset - STEP, 4):
                        assert feasible_motions(part, e, sign * tilt, mu).motions() == {"stick"}
                    r = feasible_motions(part, e, sign * (onset + STEP), mu)
                    assert r.has(first, slide if first == "slide" else roll), (mu, mc, r)
                    other = ("roll", roll) if first == "slide" else ("slide", slide)
                    assert not r.has(*other)
                    assert frictionally_unstable(part, e, palm, mu) == (first == "roll")
                    checked += 1
    assert checked >= 20


# ---------------------------------------------------------------- API semantics
def test_frictionally_unstable_and_critical_band():
    mc = mu_crit(RECT, 1, "right")
    assert mc == pytest.approx(2 / 3)
    assert frictionally_unstable(RECT, 1, "right", 0.9) is True
    assert frictionally_unstable(RECT, 1, "right", 0.2) is False
    assert frictionally_unstable(RECT, 1, "right", mc) is False  # exactly critical: no roll
    assert behavior(mc, mc) == "critical"
    assert behavior(mc, mc * (1 + 0.5 * MU_CRIT_TOL)) == "critical"
    assert behavior(mc, mc * (1 + 1e-6)) == "roll"
    # mu = 0 never rolls
    for e in RECT.stable_edges:
        for palm in ("left", "right"):
            assert frictionally_unstable(RECT, e, palm, 0.0) is False
    # downhill vertices follow the convention
    assert downhill_vertex(RECT, 0, "left") == 1 and downhill_vertex(RECT, 0, "right") == 0


def test_exactly_critical_slides_and_does_not_roll():
    """Square, mu = mu_crit = 1: past tan(tilt) = 1 sliding is feasible (uphill vertex unloaded)
    and rolling is not (empty roll window), as the derivation says."""
    square = builtin_part("square")
    assert mu_crit(square, 0, "right") == pytest.approx(1.0)
    for tilt in (math.atan(1.0) + 0.01, math.atan(1.0) + 0.2):
        r = feasible_motions(square, 0, tilt, 1.0)
        assert r.has("slide", "ll") and not r.has("roll")
    assert behavior(1.0, 1.0) == "critical"
    assert frictionally_unstable(square, 0, "right", 1.0) is False


def test_unstable_edge_and_cg_vertical():
    part = Part.create([[0, 0], [1, 0], [3, 1]])  # edge 0 unstable (centroid beyond vertex 1)
    assert mu_crit(part, 0, "left") is None and frictionally_unstable(part, 0, "left", 0.5) is None
    row = mu_crit_table(part, mus=(0.5,)).to_dict()["edges"][0]
    assert row == {"edge": 0, "vertices": [0, 1], "stable": False,
                   "mu_crit": {"left": None, "right": None}, "behavior": {}}
    quad = Part.create([[0, 0], [2, 0], [2, 1], [-1, 1]], cg=[0.0, 0.5])  # CG above vertex 0
    assert mu_crit(quad, 0, "right") is None


def test_table_json_shape_and_keys_as_given():
    doc = mu_crit_table(RECT, mus=("0.20", 0.9, "1")).to_dict()
    assert set(doc) == {"part", "edges"} and doc["part"] == "rectangle-3x2"
    e = doc["edges"][1]
    assert set(e) == {"edge", "vertices", "stable", "mu_crit", "behavior"}
    assert e["vertices"] == [1, 2] and set(e["mu_crit"]) == {"left", "right"}
    assert list(e["behavior"]) == ["0.20", "0.9", "1"]
    assert e["behavior"]["1"] == {"left": "roll", "right": "roll"}


def test_vectorized_matches_per_edge():
    rng = np.random.default_rng(8)
    for _ in range(10):
        part = random_polygon(rng, 8)
        ed = part.edges
        for palm in ("left", "right"):
            vec = mu_crit_arrays([e.foot for e in ed], [e.length for e in ed],
                                 [e.height for e in ed], palm)
            for e, v in zip(ed, vec, strict=True):
                m = mu_crit(part, e.index, palm)
                assert (m is None and np.isnan(v)) or m == pytest.approx(v)


def test_bad_inputs():
    with pytest.raises(InputError, match="palm"):
        mu_crit(RECT, 0, "up")
    with pytest.raises(InputError, match="mu: got -1"):
        frictionally_unstable(RECT, 0, "left", -1)
    with pytest.raises(InputError, match="mu: got 'abc'"):
        mu_crit_table(RECT, mus=("abc",))
    with pytest.raises(InputError, match="mu"):
        mu_crit_table(RECT, mus=("-0.5",))
    with pytest.raises(InputError, match="edge"):
        mu_crit(RECT, 4, "left")
    with pytest.raises(InputError, match="part: got 'NoneType'"):
        mu_crit(None, 0, "left")
    with pytest.raises(InputError, match="mus: got None"):
        mu_crit_table(RECT, mus=None)


# ---------------------------------------------------------------- symmetries
polygon_seeds = st.integers(min_value=0, max_value=10_000)


@settings(deadline=None, max_examples=25)
@given(seed=polygon_seeds, angle=st.floats(-math.pi, math.pi),
       dx=st.floats(-50, 50), dy=st.floats(-50, 50), scale=st.floats(0.01, 100))
def test_rigid_motion_and_scaling_leave_mu_crit_unchanged(seed, angle, dx, dy, scale):
    part = random_polygon(np.random.default_rng(seed))
    moved = part.transformed(angle, (dx, dy), scale)
    for e in part.edges:
        for palm in ("left", "right"):
            a, b = mu_crit(part, e.index, palm), mu_crit(moved, e.index, palm)
            assert (a is None) == (b is None)
            if a is not None:
                assert b == pytest.approx(a, rel=1e-7)


@settings(deadline=None, max_examples=25)
@given(seed=polygon_seeds)
def test_mirroring_swaps_the_palms(seed):
    part = random_polygon(np.random.default_rng(seed))
    mir = part.mirrored()
    n = len(part.vertices)
    for e in part.edges:
        a, b = e.vertices
        m = next(f for f in mir.edges if f.vertices == (n - 1 - b, n - 1 - a))
        for palm, other in (("left", "right"), ("right", "left")):
            x, y = mu_crit(part, e.index, palm), mu_crit(mir, m.index, other)
            assert (x is None) == (y is None)
            if x is not None:
                assert y == pytest.approx(x, rel=1e-9)
