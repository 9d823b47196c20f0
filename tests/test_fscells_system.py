"""fscells.system / fscells.planar / fscells.example: the model, its validation and its JSON form.

Known answers: the block-finger matrices derived by hand (notes/fscells-model.md), finite
differences of the contact points' relative motion on seeded random planar and spatial states,
and every bad-input case of issue 3.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from fscells.example import block_finger_system
from fscells.planar import (
    LinkEdgeContact,
    RevoluteChain,
    SurfaceContact,
    TipContact,
    planar_system,
)
from fscells.system import Contact, ContactSystem, Joint, unit_wrench
from quasistatic.errors import InputError
from quasistatic.part import Part

#: Hand closed forms vs one well-conditioned small solve with O(1) entries: round-off ~1e-15.
EXACT_TOL = 1e-12

#: Central differences with step h = 1e-6 on O(1) geometry: truncation ~h^2, round-off
#: ~1e-16 / h = 1e-10; 1e-6 covers both with margin.
FD_TOL = 1e-6

#: The spatial central difference (h = 1e-6): truncation ~h^2, round-off ~1e-10.
FD_WRENCH_TOL = 1e-7


# ---------------------------------------------------------------------------- the example


@pytest.mark.parametrize("x", [0.1, 0.5, 0.75, 1.3, 2.5])
@pytest.mark.parametrize("alpha,beta,mg", [(1.0, 2.0, 1.0), (0.7, 1.5, 3.0)])
def test_block_finger_matrices_match_hand_derivation(x, alpha, beta, mg):
    s = block_finger_system(x=x, alpha=alpha, beta=beta, mg=mg)
    g = math.hypot(x, alpha)
    sn, cs = alpha / g, x / g
    # palm columns: n = +y at (x, 0), (x + beta, 0); finger: n = (sin, -cos) at (x, alpha)
    W_n = np.array([[0, 0, sn], [1, 1, -cs], [x, x + beta, -g]])
    # project tangent t = (n_y, -n_x): palm +x, finger (-cos, -sin) with zero moment
    W_t = np.array([[1, 1, -cs], [0, 0, -sn], [0, 0, 0]])
    np.testing.assert_allclose(s.W_n, W_n, atol=EXACT_TOL)
    np.testing.assert_allclose(s.W_t, W_t, atol=EXACT_TOL)
    np.testing.assert_allclose(s.J_n, [[0], [0], [-g]], atol=EXACT_TOL)
    np.testing.assert_allclose(s.J_t, [[0], [0], [0]], atol=EXACT_TOL)
    np.testing.assert_allclose(s.g_obj, [0, -mg, -(x + beta / 2) * mg], atol=EXACT_TOL)
    np.testing.assert_allclose(s.g_man, [0.0])
    assert s.contact_names == ("palm-left", "palm-right", "finger")
    assert s.W_o is None and s.J_o is None and s.dimension == 2
    assert [j.mode for j in s.joints] == ["position"] and s.joints[0].velocity < 0


@pytest.mark.parametrize("kw", [{"mu": -0.1}, {"alpha": 0.0}, {"beta": -2.0}, {"mg": 0.0},
                                {"x": float("nan")}, {"x": "left"},
                                {"x": 1e20},        # x + beta rounds to x: a degenerate block
                                {"beta": 1e-300}])  # likewise, named by the parameters
def test_block_finger_bad_parameters(kw):
    with pytest.raises(InputError) as err:
        block_finger_system(**kw)
    assert list(kw)[0] in str(err.value)


@pytest.mark.parametrize("x", [0.0, -0.5])
def test_block_finger_outside_the_contact_formation_cell(x):
    s = block_finger_system(x=x)
    assert len(s.geometry_violations) == 1
    doc = json.loads(json.dumps(s.to_dict()))
    assert ContactSystem.from_dict(doc).geometry_violations == s.geometry_violations
    assert block_finger_system(x=0.5).geometry_violations == ()
    assert "geometry_violations" not in block_finger_system(x=0.5).to_dict()
    with pytest.raises(InputError, match="geometry_violations"):
        ContactSystem.from_dict({**doc, "geometry_violations": "overlap"})


# ---------------------------------------------------------------------------- finite differences


def _rot2(a: float) -> np.ndarray:
    return np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])


def _perp(v):
    return np.array([-v[1], v[0]])


def _random_planar_state(rng):
    """A 2-link chain whose link 2 side touches object vertex 0, a 1-link chain whose tip
    touches object edge 1, and a fixed surface under object vertex 2."""
    base = rng.uniform(-1, 1, 2)
    th = rng.uniform(-1.2, 1.2, 2)
    L = rng.uniform(0.8, 1.5, 2)
    ch1 = RevoluteChain(("j1", "j2"), tuple(base), tuple(th), tuple(L))
    pos = ch1.joint_positions()
    u = (pos[2] - pos[1]) / L[1]
    nrm = _perp(u)
    p0 = pos[1] + rng.uniform(0.3, 0.7) * (pos[2] - pos[1])
    # triangle on the +nrm side of link 2, counterclockwise
    a1 = p0 + 0.8 * nrm + 0.3 * u
    a2 = p0 + 0.5 * nrm - 0.6 * u
    verts = [p0, a1, a2]
    if (a1 - p0)[0] * (a2 - p0)[1] - (a1 - p0)[1] * (a2 - p0)[0] < 0:
        verts = [p0, a2, a1]
    part = Part.create(verts)
    e1 = part.edge(1)
    q = e1.start + rng.uniform(0.3, 0.7) * (e1.end - e1.start)
    phi = rng.uniform(-math.pi, math.pi)
    L3 = rng.uniform(0.5, 1.0)
    base2 = q - L3 * np.array([math.cos(phi), math.sin(phi)])
    ch2 = RevoluteChain(("k1",), tuple(base2), (phi,), (L3,))
    v2 = np.asarray(part.vertices[2])
    sn = _perp(rng.normal(size=2))
    sn = sn / np.linalg.norm(sn)
    if sn @ (np.asarray(part.cg) - v2) < 0:
        sn = -sn
    contacts = [
        LinkEdgeContact("edge", 0, 1, 0, 0.3),
        TipContact("tip", 1, 0, 1, 0.4),
        SurfaceContact("floor", 2, tuple(v2), tuple(sn), 0.2),
    ]
    joints = [Joint("j1", velocity=1.0), Joint("j2", velocity=-0.5), Joint("k1", velocity=0.2)]
    sys_ = planar_system(part, 1.0, [ch1, ch2], contacts, joints)
    return sys_, part, ch1, ch2


def _material_points(part, ch1, ch2, dq, dth):
    """World positions of the contacts' object and manipulator material points."""
    R = _rot2(dq[2])

    def obj(p):
        return R @ np.asarray(p) + dq[:2]

    def link_point(ch, thetas, link, p):
        # the point of link `link` that sits at p in the nominal configuration
        nominal = ch.joint_positions()
        phi0 = ch.link_angle(link)
        local = _rot2(-phi0) @ (np.asarray(p) - nominal[link])
        moved = RevoluteChain(ch.joints, ch.base, tuple(thetas), ch.lengths)
        return moved.joint_positions()[link] + _rot2(moved.link_angle(link)) @ local

    th1 = np.asarray(ch1.angles) + dth[:2]
    th2 = np.asarray(ch2.angles) + dth[2:]
    p0 = np.asarray(part.vertices[0])
    tip = ch2.joint_positions()[1]
    p2 = np.asarray(part.vertices[2])
    # object point coincident with the tip: the same body point moves rigidly
    return [
        (obj(p0), link_point(ch1, th1, 1, p0)),
        (obj(tip), link_point(ch2, th2, 0, tip)),
        (obj(p2), p2),
    ]


@pytest.mark.parametrize("seed", range(6))
def test_planar_wrenches_and_jacobians_by_finite_differences(seed):
    rng = np.random.default_rng(seed)
    s, part, ch1, ch2 = _random_planar_state(rng)
    h = 1e-6
    for k in range(6):  # perturb each of (x, y, phi, j1, j2, k1)
        e = np.zeros(6)
        e[k] = h
        plus = _material_points(part, ch1, ch2, e[:3], e[3:])
        minus = _material_points(part, ch1, ch2, -e[:3], -e[3:])
        for i, c in enumerate(s.contacts):
            rel = ((plus[i][0] - plus[i][1]) - (minus[i][0] - minus[i][1])) / (2 * h)
            for comp in ("n", "t"):
                axis = np.asarray(getattr(c, comp))
                model = (s.W(comp)[k, i] if k < 3 else -s.J(comp)[i, k - 3])
                assert float(axis @ rel) == pytest.approx(model, abs=FD_TOL)


def _rotvec(w):
    th = float(np.linalg.norm(w))
    if th == 0:
        return np.eye(3)
    k = w / th
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + math.sin(th) * K + (1 - math.cos(th)) * K @ K


@pytest.mark.parametrize("seed", range(4))
def test_spatial_unit_wrench_by_finite_differences(seed):
    """w = (n, p x n): n . d/de (R(e w) p + e v) at e = 0 equals w . (v, w)."""
    rng = np.random.default_rng(100 + seed)
    p, n = rng.normal(size=3), rng.normal(size=3)
    n /= np.linalg.norm(n)
    twist = rng.normal(size=6)
    h = 1e-6
    fwd = _rotvec(h * twist[3:]) @ p + h * twist[:3]
    bwd = _rotvec(-h * twist[3:]) @ p - h * twist[:3]
    fd = float(n @ (fwd - bwd) / (2 * h))
    assert fd == pytest.approx(unit_wrench(p, n) @ twist, abs=FD_WRENCH_TOL)


# ---------------------------------------------------------------------------- JSON round trip


def test_json_round_trip_of_the_example():
    s = block_finger_system(x=0.4, mu=0.3)
    doc = json.loads(json.dumps(s.to_dict()))
    t = ContactSystem.from_dict(doc)
    for key in ("W_n", "W_t", "J_n", "J_t", "g_obj", "g_man"):
        np.testing.assert_array_equal(getattr(s, key), getattr(t, key))
    assert t.contacts == s.contacts and t.joints == s.joints
    assert doc["format"] == "fscells-system" and doc["dimension"] == 2


def test_wrenches_computed_from_frames_when_omitted():
    doc = block_finger_system(x=0.6).to_dict()
    for c in doc["contacts"]:
        del c["w_n"], c["w_t"]
    t = ContactSystem.from_dict(doc)
    np.testing.assert_allclose(t.W_n, block_finger_system(x=0.6).W_n, atol=EXACT_TOL)


def _spatial_321(gravity=(-0.2, -0.3, -1.0), pusher=None):
    """3-2-1 fixture of a unit cube (frictionless): floor z=0 (3), wall x=0 (2), wall y=0 (1)."""
    pts = [((0.2, 0.2, 0.0), (0, 0, 1)), ((0.8, 0.2, 0.0), (0, 0, 1)), ((0.5, 0.8, 0.0), (0, 0, 1)),
           ((0.0, 0.2, 0.5), (1, 0, 0)), ((0.0, 0.8, 0.5), (1, 0, 0)), ((0.5, 0.0, 0.5), (0, 1, 0))]
    contacts = []
    for k, (p, n) in enumerate(pts):
        n = np.array(n, float)
        t = np.roll(n, 1)
        contacts.append(Contact(f"c{k}", 0.0, "sliding", p, tuple(n), tuple(t),
                                tuple(np.cross(n, t))))
    return contacts


def test_spatial_system_from_frames():
    contacts = _spatial_321()
    g = np.array([-0.2, -0.3, -1.0])
    cg = np.array([0.5, 0.5, 0.5])
    s = ContactSystem(3, tuple(contacts), (), g_obj=np.concatenate([g, np.cross(cg, g)]))
    assert s.W_n.shape == (6, 6) and s.W_o.shape == (6, 6) and s.J_n.shape == (6, 0)
    np.testing.assert_allclose(s.W_n[:, 3], [1, 0, 0, 0, 0.5, -0.2])


# ---------------------------------------------------------------------------- bad input


def _example_doc():
    return block_finger_system().to_dict()


def test_shape_mismatch():
    s = block_finger_system()
    with pytest.raises(InputError, match="W_n"):
        ContactSystem(2, s.contacts, s.joints, W_n=s.W_n[:, :2], W_t=s.W_t, J_n=s.J_n,
                      J_t=s.J_t, g_obj=s.g_obj)
    with pytest.raises(InputError, match="J_t"):
        ContactSystem(2, s.contacts, s.joints, W_n=s.W_n, W_t=s.W_t, J_n=s.J_n,
                      J_t=np.zeros((3, 2)), g_obj=s.g_obj)
    with pytest.raises(InputError, match="g_obj"):
        ContactSystem(2, s.contacts, s.joints, W_n=s.W_n, W_t=s.W_t, J_n=s.J_n, J_t=s.J_t,
                      g_obj=[0, 1])
    doc = _example_doc()
    doc["contacts"][0]["w_n"] = [0, 1]
    with pytest.raises(InputError, match="w_n"):
        ContactSystem.from_dict(doc)


def test_negative_mu_and_rolling_without_friction():
    with pytest.raises(InputError, match="mu"):
        Contact("a", -0.5)
    with pytest.raises(InputError, match="rolling"):
        Contact("a", 0.0, "rolling")
    doc = _example_doc()
    doc["contacts"][1]["mu"] = -1
    with pytest.raises(InputError, match=r"contacts\[palm-right\]\.mu"):
        ContactSystem.from_dict(doc)
    doc = _example_doc()
    doc["contacts"][0].update(mu=0.0, interaction="rolling")
    with pytest.raises(InputError, match="rolling"):
        ContactSystem.from_dict(doc)


def test_unknown_names():
    s = block_finger_system()
    with pytest.raises(InputError, match="contact"):
        s.with_interactions({"palm-middle": "rolling"})
    with pytest.raises(InputError, match="joint"):
        s.with_joints({"thumb": {"mode": "effort", "effort": 1.0}})
    doc = _example_doc()
    doc["contacts"][2]["j_n"] = {"thumb": 1.0}
    with pytest.raises(InputError, match="thumb"):
        ContactSystem.from_dict(doc)
    doc = _example_doc()
    doc["g_man"] = {"wrist": 0.0}
    with pytest.raises(InputError, match="wrist"):
        ContactSystem.from_dict(doc)
    with pytest.raises(InputError, match="joints"):
        planar_system(Part.create([(1, 0), (2, 0), (2, 1), (1, 1)]), 1.0,
                      [RevoluteChain(("a",), (0, 0), (0.5,), (2.0,))], [], [Joint("b", velocity=1)])


@pytest.mark.parametrize("mutate,field", [
    (lambda d: d.update(dimension=4), "dimension"),
    (lambda d: d.update(format="other"), "format"),
    (lambda d: d.update(extra=1), "system"),
    (lambda d: d["joints"][0].update(mode="torque"), "mode"),
    (lambda d: d["joints"][0].pop("velocity"), "velocity"),
    (lambda d: d["contacts"][0].update(interaction="slipping"), "interaction"),
    (lambda d: d["contacts"][0].update(n=[0.0, 2.0]), "unit vector"),
    (lambda d: d["contacts"][0].update(sliding=[0.0]), "sliding"),
    (lambda d: d["contacts"][0].update(name="palm-right"), "unique"),
    (lambda d: d["contacts"][0].pop("mu"), "mu"),
    (lambda d: d.update(contacts=[]), "contacts"),
    (lambda d: d["contacts"][0].update(w_t=[1, 0, "a"]), "w_t"),
    (lambda d: d["contacts"][0].update(j_n={"finger": "a"}), r"j_n\.finger.*a finite number"),
])
def test_malformed_documents(mutate, field):
    doc = _example_doc()
    mutate(doc)
    with pytest.raises(InputError, match=field):
        ContactSystem.from_dict(doc)


def test_rolling_contact_rejects_sliding_direction_and_frictionless_flag():
    with pytest.raises(InputError, match="sliding"):
        Contact("a", 0.5, "rolling", sliding=(1.0,))
    s = block_finger_system(mu=0.0)
    assert s.frictionless
    with pytest.raises(InputError, match="rolling"):
        s.with_interactions({"finger": "rolling"})


def test_planar_geometry_must_be_in_the_contact_formation():
    block = Part.create([(1, 0), (3, 0), (3, 1), (1, 1)])
    finger = RevoluteChain(("f",), (0.0, 0.0), (math.atan2(1.0, 1.0) + 0.01,), (3.0,))
    with pytest.raises(InputError, match="on link"):
        planar_system(block, 1.0, [finger], [LinkEdgeContact("f", 0, 0, 3, 0.5)],
                      [Joint("f", velocity=-1.0)])
    with pytest.raises(InputError, match="surface"):
        planar_system(block, 1.0, [], [SurfaceContact("p", 2, (0, 0), (0, 1), 0.5)], [])


def test_package_imports_sympy_lazily_and_exports_every_name():
    """``import fscells`` (every CLI call) must not import sympy; each name in ``__all__``
    (the symbolic ones through the package ``__getattr__``) must still resolve."""
    import os
    import subprocess
    import sys
    from pathlib import Path

    import fscells

    root = str(Path(fscells.__file__).resolve().parents[1])
    env = dict(os.environ, PYTHONPATH=root)
    code = ("import sys, fscells; assert 'sympy' not in sys.modules, 'sympy imported eagerly'; "
            "from fscells import *; import fscells as f; "
            "missing = [n for n in f.__all__ if n not in globals()]; "
            "assert not missing, missing; assert 'sympy' in sys.modules")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env,
                       check=False)
    assert r.returncode == 0, r.stderr
