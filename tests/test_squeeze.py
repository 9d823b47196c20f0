"""Squeezes of the two-palm device as FS-cell contact systems (fscells.device).

Known answers: the mapped Fig. 4 example (block alpha x beta on its long edge, corner at
x = alpha / tan(phi)) gives the block-finger example's c_A, jamming matrix and FS-cell (0, 3/4) at
mu = 0.5, and mu_jam = tan(phi / 2) (the root of D = alpha (1 - mu^2) - 2 mu x); the symbolic
route agrees with the numeric ``analyze`` on seeded random polygons; mirroring swaps the palms and
scaling keeps every verdict; degenerate configurations carry a reason.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from fscells import analyze, block_finger_system
from fscells.device import (
    MU_JAM_MAX,
    baseline_shape,
    classify,
    mu_jam,
    squeeze,
    squeeze_configuration,
    squeeze_derivation,
    squeeze_walk,
)
from fscells.device.mu_jam import canonical_arrays, mu_jam_batch, slide_sign
from quasistatic import InputError, Part, builtin_part
from tests.polygons import random_part

#: Agreement of the lambdified route with the numeric one: both evaluate O(1) closed forms or
#: solve 3x3 systems of O(1) entries, so they agree to ~1e-12; 1e-8 leaves room for
#: ill-conditioned cases near a singular W_Amu.
ROUTE_TOL = 1e-8

#: Cases within this relative distance of a verdict change (mu near mu_jam, a force near 0) are
#: not compared verdict by verdict: there the numeric tolerances (FORCE_TOL, JAM_TOL) decide.
BOUNDARY_MARGIN = 1e-3


def block(alpha: float = 1.0, beta: float = 2.0) -> Part:
    return Part.create([(0, 0), (beta, 0), (beta, alpha), (0, alpha)], name="block")


# ------------------------------------------------------------------------------ Fig. 4 mapping
@pytest.mark.parametrize("x", [0.25, 0.5, 0.7, 1.0, 1.5])
def test_block_finger_mapping_same_c_A_jamming_matrix_and_cell(x):
    alpha, beta, mu = 1.0, 2.0, 0.5
    phi = math.atan2(alpha, x)
    r = squeeze(block(alpha, beta), 0, "right", phi, mu)
    pts = [c.point for c in r.config.contacts]
    assert np.allclose(pts, [(x, 0), (x + beta, 0), (x, alpha)], atol=1e-12)
    ref = analyze(block_finger_system(x=x, mu=mu, alpha=alpha, beta=beta))
    assert np.allclose(r.report.contact_forces, ref.contact_forces, atol=ROUTE_TOL)
    # the Q (finger) row is the example's single row; P's row equals it (the forces the
    # conversion adds are internal to part + palms: the two hinge torques cancel, signs X = -+)
    assert r.report.jammed_joints == ("right", "left")
    for row in r.report.jamming_matrix:
        assert np.allclose(row, ref.jamming_matrix[0], atol=ROUTE_TOL)
    assert r.first_order_stable == ref.first_order_stable == (x < 0.75)
    assert r.jamming_possible == ref.jamming_possible
    assert r.mu_jam == pytest.approx(math.tan(phi / 2), abs=1e-12)


def test_block_finger_fs_cell_is_zero_to_three_quarters():
    """FS-cell (0, 3/4) at mu = 1/2 in x = alpha / tan(phi): the node's FS openings are
    (atan(4/3), pi/2); mu_jam(x = 3/4) = 1/2 exactly."""
    from fscells.device import node_squeeze

    ns = node_squeeze(baseline_shape(block(), 0, "right"), 0.5)
    assert len(ns.fs_openings) == 1
    lo, hi = ns.fs_openings[0]
    assert lo == pytest.approx(math.atan(4 / 3), abs=1e-8)      # x = 3/4
    assert hi == pytest.approx(math.pi / 2, abs=1e-8)           # x = 0 (edge-edge beyond)
    cfg = squeeze_configuration(block(), 0, "right", math.atan(4 / 3))
    assert mu_jam(cfg) == pytest.approx(0.5, abs=1e-12)
    for x in np.linspace(0.02, 2.5, 25):
        if abs(x - 0.75) < 1e-3:
            continue
        assert squeeze(block(), 0, "right", math.atan2(1.0, x), 0.5).first_order_stable == (
            x < 0.75)


def test_symbolic_c_A_is_eq_43_at_the_paper_values():
    import sympy as sp

    d = squeeze_derivation()
    a, b, r, g, s, c, u, mu = d.symbols
    x = sp.Symbol("x", positive=True)
    gam = sp.sqrt(x**2 + 1)
    sub = {a: x, b: x + 2, r: gam, g: x + 1, s: 1 / gam, c: x / gam, u: -1, mu: sp.Rational(1, 2)}
    cA = [sp.simplify(e.subs(sub)) for e in d.c_A]
    eq43 = [-(3 + x) / (8 * x - 6), 5 * (x - 1) / (2 * (4 * x - 3)), -2 * gam / (4 * x - 3)]
    assert all(sp.simplify(p - q) == 0 for p, q in zip(cA, eq43, strict=True))


# ------------------------------------------------------------------------------ symbolic vs numeric
def _random_cases(seed: int, count: int):
    rng = np.random.default_rng(seed)
    out = []
    while len(out) < count:
        part = random_part(rng, int(rng.integers(3, 9)), uniform=bool(rng.integers(2)))
        if not part.stable_edges:
            continue
        e = int(rng.choice(part.stable_edges))
        palm = ("left", "right")[int(rng.integers(2))]
        phi = float(rng.uniform(0.15, 3.0))
        cfg = squeeze_configuration(part, e, palm, phi)
        if cfg.degenerate is None:
            out.append((part, cfg, float(rng.uniform(0.02, 1.5))))
    return out


def test_symbolic_vs_numeric_on_random_polygons():
    d = squeeze_derivation()
    compared = {"stable": 0, "unstable": 0, "jam": 0}
    for part, cfg, mu in _random_cases(2026, 40):
        a, b, r, g, s, c = (float(v[0]) for v in canonical_arrays([cfg]))
        u = float(slide_sign(a, b, r, g, s, c))
        rep = squeeze(part, cfg.edge, cfg.palm, cfg.opening, mu).report
        # sliding directions from eq. (4) agree (numeric: object minus manipulator along t; the
        # mirror image of a left-palm squeeze reverses t = (n_y, -n_x))
        flip = 1.0 if cfg.palm == "right" else -1.0
        assert rep.sliding_directions[2]["direction"][0] == pytest.approx(flip * u)
        cA = d.f_c_A(a, b, r, g, s, c, u, mu)
        M = d.f_jam(a, b, r, g, s, c, u, mu)
        assert rep.contact_forces is not None
        assert np.allclose(rep.contact_forces, cA, rtol=ROUTE_TOL, atol=ROUTE_TOL)
        for row in rep.jamming_matrix:
            assert np.allclose(row, M, rtol=ROUTE_TOL, atol=ROUTE_TOL)
        stable, jam = classify(a, b, r, g, s, c, u, mu)
        mj = mu_jam(cfg)
        near = (mj is not None and abs(mu - mj) <= BOUNDARY_MARGIN * max(mj, 1.0)) or (
            np.min(np.abs(cA)) <= BOUNDARY_MARGIN * np.max(np.abs(cA)))
        if near:
            continue
        assert bool(stable) == rep.first_order_stable
        assert bool(jam) == rep.jamming_possible
        compared["stable" if stable else "unstable"] += 1
        compared["jam"] += bool(jam)
    assert compared["stable"] >= 5 and compared["unstable"] >= 5 and compared["jam"] >= 3


def test_mu_jam_is_where_the_numeric_route_changes_verdict():
    """mu_jam from the roots of the derived expressions: the numeric analysis is first-order
    stable just below it and not just above it (and never below it when it is 0)."""
    seen = 0
    for part, cfg, _ in _random_cases(7, 25):
        mj = mu_jam(cfg)
        def sys_at(m, part=part, cfg=cfg):
            return squeeze(part, cfg.edge, cfg.palm, cfg.opening, m)

        if mj is None:
            assert sys_at(0.5 * MU_JAM_MAX).first_order_stable
            continue
        if mj == 0.0:
            assert not sys_at(1e-3).first_order_stable
            continue
        assert sys_at(mj * (1 - 1e-4)).first_order_stable
        assert not sys_at(mj * (1 + 1e-4)).first_order_stable
        seen += 1
    assert seen >= 5


def test_stored_lambdified_module_equals_the_derivation():
    """The numeric functions evaluate the generated module; it must be the derivation's text."""
    import importlib
    import pathlib

    mj = importlib.import_module("fscells.device.mu_jam")  # the function mu_jam shadows the name
    stored = pathlib.Path(mj.__file__).with_name(mj._CACHE_MODULE).read_text("utf-8")
    assert stored == mj.lambdified_source(), (
        "fscells/device/_mu_jam_lambdified.py is stale: run python -c 'from "
        "fscells.device.mu_jam import write_lambdified; write_lambdified()'")


#: The generated functions and sympy's lambdify of the derivation evaluate the same rational
#: expressions (common subexpressions possibly grouped differently): a few ulps of round-off
#: relative to the entries' scale.
LAMBDIFY_RTOL = 1e-12


def test_generated_functions_agree_with_the_derivation_on_random_inputs():
    from fscells.device.mu_jam import lambdified

    d, gen = squeeze_derivation(), lambdified()
    rng = np.random.default_rng(12)
    n = 2000
    a = rng.uniform(-2, 2, n)
    b = a + rng.uniform(0.1, 3, n)
    r, g = rng.uniform(0.1, 4, n), rng.uniform(-2, 4, n)
    phi = rng.uniform(0.05, math.pi - 0.05, n)
    s, c = np.sin(phi), np.cos(phi)
    u, mu = rng.choice([-1.0, 1.0], n), rng.uniform(0, 2, n)
    geo = (a, b, r, g, s, c)
    for name, args in (("f_c_A", (*geo, u, mu)), ("f_det", (*geo, u, mu)),
                       ("f_jam", (*geo, u, mu)), ("f_slide", geo),
                       ("f_coefficients", (*geo, u))):
        want, got = getattr(d, name)(*args), getattr(gen, name)(*args)
        assert got.shape == want.shape
        scale = np.maximum(1.0, np.abs(want))
        assert np.all(np.abs(got - want) <= LAMBDIFY_RTOL * scale), name
    assert gen.n_polynomials == d.n_polynomials


def test_mu_jam_batch_matches_single_and_broadcasts():
    cases = _random_cases(11, 12)
    arrs = canonical_arrays([c for _, c, _ in cases])
    batch = mu_jam_batch(*arrs)
    single = [mu_jam(c) for _, c, _ in cases]
    for v, w in zip(batch, single, strict=True):
        assert (math.isnan(v) and w is None) or v == pytest.approx(w, abs=1e-12)


# ------------------------------------------------------------------------------ symmetries
def _mirror_edge(part: Part, mirrored: Part, e: int) -> int:
    n = len(part.vertices)
    want = {n - 1 - k for k in part.edges[e].vertices}
    return next(j for j, ed in enumerate(mirrored.edges) if set(ed.vertices) == want)


def _verdicts(r):
    return (r.first_order_stable, r.jamming_possible, r.degenerate is None,
            None if r.mu_jam is None else round(r.mu_jam, 9))


def test_mirroring_swaps_palms_and_keeps_every_verdict():
    rng = np.random.default_rng(3)
    for _ in range(6):
        part = random_part(rng, int(rng.integers(4, 8)))
        mir = part.mirrored()
        for e in part.stable_edges[:2]:
            j = _mirror_edge(part, mir, e)
            for palm, other in (("left", "right"), ("right", "left")):
                for phi in (0.4, 1.1, 2.2):
                    a = squeeze(part, e, palm, phi, 0.4)
                    b = squeeze(mir, j, other, phi, 0.4)
                    assert _verdicts(a) == _verdicts(b)
                    pa = np.array([c.point for c in a.config.contacts])
                    pb = np.array([c.point for c in b.config.contacts])
                    assert np.allclose(pa * [-1, 1], pb, atol=1e-9)


def test_scaling_rotating_translating_keeps_every_verdict():
    rng = np.random.default_rng(4)
    for _ in range(5):
        part = random_part(rng, int(rng.integers(4, 8)))
        big = part.transformed(angle=0.7, offset=(3.0, -2.0), scale=2.5)
        for e in part.stable_edges[:2]:
            for palm in ("left", "right"):
                for phi in (0.5, 1.3, 2.4):
                    assert _verdicts(squeeze(part, e, palm, phi, 0.6)) == _verdicts(
                        squeeze(big, e, palm, phi, 0.6))


# ------------------------------------------------------------------------------ degenerate
def test_degenerate_configurations_and_opening_squeezes():
    rect = builtin_part("rectangle-3x2")
    flat = squeeze(rect, 0, "right", math.pi / 2, 0.5)
    assert flat.degenerate.startswith("edge-edge") and flat.mu_jam is None
    assert len(flat.config.contacts) == 4 and not flat.first_order_stable
    hinge = squeeze(rect, 0, "left", 2.0, 0.5)
    assert hinge.degenerate.startswith("vertex-vertex") and hinge.mu_jam is None
    assert not hinge.report.geometry_ok and not hinge.first_order_stable
    floor = squeeze(rect, 0, "left", math.pi, 0.5)
    assert floor.degenerate.startswith("opening pi") and len(floor.config.contacts) == 2
    opening = squeeze(rect, 0, "right", 1.2, 0.9, closing=False)
    assert opening.closing is False and opening.jamming_possible is False
    assert opening.first_order_stable is None and opening.mu_jam is None
    assert opening.report.interactions[2] == "breaking"
    # mu = 0: never first-order stable (only Q pushes sideways: its force vanishes)
    assert squeeze(rect, 0, "right", 1.2, 0.0).first_order_stable is False


@pytest.mark.parametrize("args,field", [
    ((2, "right", 1.0, 0.5), "edge"),            # edge 2 of the trapezoid is unstable
    ((0, "middle", 1.0, 0.5), "palm"),
    ((0, "right", 0.0, 0.5), "opening"),
    ((0, "right", 3.5, 0.5), "opening"),
    ((0, "right", 1.0, -0.1), "mu"),
    ((7, "right", 1.0, 0.5), "edge"),
])
def test_bad_input_names_the_field(args, field):
    part = Part.create([(0, 0), (4, 0), (0.5, 1), (0, 1)])
    assert not part.edges[2].stable
    with pytest.raises(InputError, match=field):
        squeeze(part, *args)


# ------------------------------------------------------------------------------ walks
def test_baseline_shape_reproduces_the_contact_pose():
    rng = np.random.default_rng(9)
    for _ in range(6):
        part = random_part(rng, int(rng.integers(4, 9)))
        for e in part.stable_edges[:2]:
            for palm in ("left", "right"):
                shape = baseline_shape(part, e, palm)
                for phi in rng.uniform(0.1, 3.0, 6):
                    cfg = squeeze_configuration(part, e, palm, float(phi))
                    a, b, r, g, s, c, hinge = shape.parameters(float(phi))
                    if cfg.degenerate is not None:
                        continue
                    assert not hinge
                    assert cfg.touching == (int(shape.touching(float(phi))),)
                    assert np.allclose(cfg.canonical, (a, b, r, g), atol=1e-9)


def test_squeeze_walk_counts_configurations_and_takes_the_worst():
    rect = builtin_part("rectangle-3x2")
    w = squeeze_walk(rect, 0, "right", 1.4, 1.0, 0.5)       # mu_jam = tan(phi/2), min at 1.0
    assert (w.closing, w.configurations) == (True, 1)
    assert w.mu_jam == pytest.approx(math.tan(0.5), abs=1e-12)
    assert w.first_order_stable is True and w.jamming_possible is False
    w = squeeze_walk(rect, 0, "right", 1.4, 0.8, 0.5)       # tan(0.4) < 0.5 at the end
    assert w.first_order_stable is False and w.jamming_possible is True
    w = squeeze_walk(rect, 0, "right", 2.0, 1.2, 0.5)       # hinge until pi/2, then the corner
    assert w.configurations == 2 and w.mu_jam == pytest.approx(math.tan(0.6), abs=1e-12)
    w = squeeze_walk(rect, 0, "right", 1.0, 1.4, 0.5)       # opening: cannot jam
    assert (w.closing, w.first_order_stable, w.jamming_possible) == (False, None, False)
    w = squeeze_walk(rect, 0, "right", 2.5, 2.0, 0.5)       # at the hinge throughout
    assert w.configurations == 1 and w.first_order_stable is None and w.mu_jam is None


def test_the_far_contact_at_a_right_angle_does_not_slide_in_every_frame():
    """At phi = pi/2 the touching vertex's sliding speed along the rising palm is zero by the
    geometry, and round-off of ~1e-16 must not decide whether it slides: scaled and mirrored
    parts get the verdict of the symbolic route (u = 0: not first-order stable, mu_jam = 0).
    1e-11 rad off the right angle it slides in both routes."""
    pent = Part.create([[0, 0], [2, 0], [2.5, 1], [1, 2], [-0.5, 1]])
    hexagon = builtin_part("hexagon")
    cases = [(pent.transformed(scale=k), 1, "right") for k in (1.0, 1.5, 3.0)]
    cases += [(hexagon, 0, "left"), (hexagon, 0, "right"), (hexagon.mirrored(), 0, "left")]
    for part, edge, palm in cases:
        for phi in (math.pi / 2, math.pi / 2 - 1e-14, math.pi / 2 + 1e-14):
            r = squeeze(part, edge, palm, phi, 0.5)
            assert (r.first_order_stable, r.mu_jam) == (False, 0.0)
    for k in (1.0, 1.5, 3.0):
        r = squeeze(pent.transformed(scale=k), 1, "right", math.pi / 2 - 1e-11, 0.5)
        assert r.first_order_stable is True and r.mu_jam == pytest.approx(1.0, abs=1e-9)


def test_squeezes_next_to_pi_are_at_the_hinge_in_every_frame():
    """Just below pi the contact pose carries an error of ~eps * size / sin(phi) (a vertex of
    the rectangle 2.2e-4 off the hinge at pi - 1e-12): the squeeze is the vertex-at-hinge
    degenerate one in every frame, not an InputError or an analysed pose."""
    rect = builtin_part("rectangle-3x2")
    frames = [rect, rect.transformed(angle=1.0), rect.transformed(offset=(100.0, -37.0)),
              rect.transformed(scale=1e-3), rect.transformed(scale=1e3)]
    for eps in (1e-6, 1e-7, 3e-8, 1e-10, 1e-12):
        for part in frames:
            for palm in ("left", "right"):
                r = squeeze(part, 0, palm, math.pi - eps, 0.5)
                assert r.degenerate.startswith("vertex-vertex at the hinge")
                assert r.first_order_stable is False and r.mu_jam is None


def test_a_vertex_touching_q_just_behind_the_hinge_is_at_the_hinge():
    """1e-9 below an opening where an edge lies flat on Q from the hinge, the pose can put the
    touching vertex a few 1e-9 behind the hinge; it is at the hinge (edge-edge from the hinge),
    in every frame, and no squeeze near there raises."""
    tri = Part.create([[-0.5115774250257223, -1.319734434619327],
                       [-0.11138947663500434, -1.208305876406968],
                       [0.4631989166852292, -0.897423370534406]],
                      cg=[-0.12951427385390069, -1.176259156921551])
    critical = 2.917206896282462  # baseline_shape(tri, 0, "left").critical[0]
    frames = [tri, tri.transformed(scale=0.01), tri.transformed(angle=1.3),
              tri.transformed(scale=100.0, offset=(3.0, 1.0))]
    for part in frames:
        assert squeeze(part, 0, "left", critical - 1e-9, 0.5).degenerate.startswith("edge-edge")
        for d in (0.0, 5e-10, 1.5e-9, 3e-9, 1e-7):
            assert squeeze(part, 0, "left", critical - d, 0.5).first_order_stable is False
