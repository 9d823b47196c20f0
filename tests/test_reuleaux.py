"""Reuleaux center-of-rotation enumeration (Sec. 2.3.1): hand counts, left/right, sampling.

Known answers: two contacts on one edge give exactly the 10 motion strings of the issue; the
left/right convention is checked against Fig. 2.7's rule by direct velocity computation; an
independent dense sampling of centers and translation directions finds no motion class that the
enumeration missed; the contact-force cone of every class dissipates energy for its motion.
"""

import math

import numpy as np
import pytest

from quasistatic import InputError, PointContact, contact_force_cone, enumerate_motion_classes
from quasistatic.reuleaux import class_twist_constraints, contact_modes

EDGE = [PointContact.create([0.0, 0.0], [0.0, 1.0]), PointContact.create([1.0, 0.0], [0.0, 1.0])]


def test_two_contacts_on_one_edge_hand_count():
    classes = enumerate_motion_classes(EDGE)
    strings = {c.modes for c in classes}
    assert strings == {"bb", "fb", "bf", "lb", "bl", "rb", "br", "ff", "ll", "rr"}
    assert len(strings) == 10
    by_key = {c.key: c for c in classes}
    # 'bb' three times: ccw left of both, cw right of both, translation away from the palm
    assert {k for k in by_key if k[0] == "bb"} == {("bb", 1), ("bb", -1), ("bb", 0)}
    assert len(classes) == 12
    # rolling about a contact: fixed there, the other contact lifts
    np.testing.assert_allclose(by_key[("fb", 1)].center, [0, 0])
    np.testing.assert_allclose(by_key[("bf", -1)].center, [1, 0])
    # sliding on the normal line x = 0: above the contact ccw -> right, below -> left
    assert by_key[("rb", 1)].center[1] > 0 and by_key[("lb", 1)].center[1] < 0
    assert by_key[("bl", -1)].center[1] > 0 and by_key[("br", -1)].center[1] < 0
    np.testing.assert_allclose(by_key[("ll", 0)].direction, [-1, 0], atol=1e-12)
    assert by_key[("ff", 0)].kind == "stick"


def test_left_right_definition():
    """'l' = the contact point moves along -t, t = (n_y, -n_x); for a palm below, -x."""
    c = [([0.0, 0.0], [0.0, 1.0])]
    assert contact_modes(c, direction=[-1.0, 0.0]) == "l"
    assert contact_modes(c, direction=[1.0, 0.0]) == "r"
    assert contact_modes(c, direction=[0.0, 1.0]) == "b"
    assert contact_modes(c, direction=[0.0, -1.0]) is None  # penetrates
    # Fig. 2.7: centers left of the normal line admit only ccw rotation
    assert contact_modes(c, center=[-1.0, 0.3], sense=1) == "b"
    assert contact_modes(c, center=[-1.0, 0.3], sense=-1) is None
    assert contact_modes(c, center=[1.0, 0.3], sense=-1) == "b"
    # a wall on the right (n = -x): t = (0, 1), 'r' = moving up
    w = [([0.0, 0.0], [-1.0, 0.0])]
    assert contact_modes(w, direction=[0.0, 1.0]) == "r"


def _velocity_modes(contacts, center, sense, direction, tol=1e-9):
    """Independent re-implementation of the per-contact rule, for the sampling check."""
    out = []
    for p, n in contacts:
        p, n = np.asarray(p, float), np.asarray(n, float) / np.linalg.norm(n)
        t = np.array([n[1], -n[0]])
        if center is None:
            v = np.asarray(direction, float)
        else:
            d = p - np.asarray(center, float)
            v = sense * np.array([-d[1], d[0]])
        vn, vt = v @ n, v @ t
        if vn < -tol:
            return None
        out.append("b" if vn > tol else ("l" if vt < -tol else ("r" if vt > tol else "f")))
    return "".join(out)


def _sampled_keys(contacts, rng, count=3000):
    pts = np.array([p for p, _ in contacts], float)
    lo, hi = pts.min(axis=0) - 3, pts.max(axis=0) + 3
    keys = set()
    lines = [(np.asarray(p, float), np.asarray(n, float) / np.linalg.norm(n)) for p, n in contacts]
    centers = list(rng.uniform(lo, hi, size=(count, 2)))
    for p, n in lines:  # points on every normal line, and the contact points
        centers += [p + lam * n for lam in rng.uniform(-8, 8, size=count // 4)]
        centers.append(p)
    for i in range(len(lines)):  # intersection points
        for j in range(i + 1, len(lines)):
            (p, n), (q, m) = lines[i], lines[j]
            A = np.column_stack([n, -m])
            if abs(np.linalg.det(A)) > 1e-9:
                lam = np.linalg.solve(A, q - p)
                centers.append(p + lam[0] * n)
    for c in centers:
        for s in (1, -1):
            m = _velocity_modes(contacts, c, s, None)
            if m is not None:
                keys.add((m, s))
    angles = list(rng.uniform(0, 2 * math.pi, count))
    for _, n in lines:
        angles += [math.atan2(-n[0], n[1]), math.atan2(n[0], -n[1])]
    for a in angles:
        m = _velocity_modes(contacts, None, 0, [math.cos(a), math.sin(a)])
        if m is not None:
            keys.add((m, 0))
    keys.add(("f" * len(contacts), 0))
    return keys


CONTACT_SETS = {
    "edge": [([0, 0], [0, 1]), ([1, 0], [0, 1])],
    "corner": [([0, 0], [0, 1]), ([1, 0], [0, 1]), ([2, 1], [-1, 0])],
    "coincident-lines": [([0, 0], [0, 1]), ([0, 2], [0, -1])],
    "parallel-opposed": [([0, 0], [0, 1]), ([1, 2], [0, -1])],
    "triangle-normals": [([0, 0], [0, 1]), ([2, 0], [-1, 1]), ([1, 2], [0.3, -1])],
}


@pytest.mark.parametrize("name", sorted(CONTACT_SETS))
def test_enumeration_matches_dense_sampling(name):
    contacts = CONTACT_SETS[name]
    classes = enumerate_motion_classes(contacts)
    keys = {c.key for c in classes}
    assert len(keys) == len(classes)  # each (modes, sense) once
    # every enumerated class is realized by its representative
    for c in classes:
        if c.kind == "stick":
            continue
        got = _velocity_modes(contacts, c.center, c.sense, c.direction)
        assert got == c.modes, (c, got)
    sampled = _sampled_keys(contacts, np.random.default_rng(5))
    assert sampled <= keys, sampled - keys  # nothing missed


def test_random_contacts_sampling_is_covered():
    rng = np.random.default_rng(2024)
    for _ in range(6):
        k = int(rng.integers(2, 4))
        contacts = [(rng.normal(size=2), rng.normal(size=2)) for _ in range(k)]
        keys = {c.key for c in enumerate_motion_classes(contacts)}
        assert _sampled_keys(contacts, rng, 1500) <= keys


def test_contact_force_cone_columns():
    cg, rho, mu = [0.5, 1.0], 0.8, 0.4
    cf = contact_force_cone(EDGE, "lf", mu, cg, rho)
    assert cf.shape == (3, 3)
    from quasistatic import friction_cone_edges

    e0 = friction_cone_edges(EDGE[0].point, EDGE[0].normal, mu, cg, rho)
    e1 = friction_cone_edges(EDGE[1].point, EDGE[1].normal, mu, cg, rho)
    np.testing.assert_allclose(cf[:, 0], e0[:, 0])  # 'l' -> n + mu t
    np.testing.assert_allclose(cf[:, 1:], e1)  # 'f' -> both edges
    np.testing.assert_allclose(contact_force_cone(EDGE, "rb", mu, cg, rho)[:, 0], e0[:, 1])
    assert contact_force_cone(EDGE, "bb", mu, cg, rho).shape == (3, 0)
    zero = contact_force_cone(EDGE, "fb", 0.0, cg, rho)  # mu = 0: both edges are the normal
    np.testing.assert_allclose(zero[:, 0], zero[:, 1])


@pytest.mark.parametrize("name", sorted(CONTACT_SETS))
def test_contact_forces_never_do_positive_work(name):
    """Friction opposes sliding: every CF column has power <= 0 on its class's twists."""
    contacts = CONTACT_SETS[name]
    cg, rho, mu = np.array([0.4, 0.7]), 0.9, 0.6
    for c in enumerate_motion_classes(contacts):
        if c.kind == "stick":
            continue
        cf = contact_force_cone(contacts, c.modes, mu, cg, rho)
        if c.center is None:
            a = np.array([c.direction[0], c.direction[1], 0.0])
        else:
            r = c.center - cg
            a = c.sense * np.array([r[1], -r[0], rho])  # (r_y, -r_x, 1) sgn(omega), rho units
        E, G = class_twist_constraints(contacts, c, cg, rho)
        np.testing.assert_allclose(E @ a, 0, atol=1e-9)
        assert np.all(G @ a > 0)
        assert np.all(cf.T @ a <= 1e-9)


def test_bad_inputs():
    with pytest.raises(InputError, match="at least one point contact"):
        enumerate_motion_classes([])
    for bad in (None, "ab"):
        with pytest.raises(InputError, match="contacts: got"):
            enumerate_motion_classes(bad)
    with pytest.raises(InputError, match="contact.normal"):
        PointContact.create([0, 0], [0, 0])
    with pytest.raises(InputError, match="contact.point: got 'ab'"):
        PointContact.create("ab", [0, 1])
    with pytest.raises(InputError, match="contact.normal: got"):
        PointContact.create([0, 0], ["a", 1])
    with pytest.raises(InputError, match="modes"):
        contact_force_cone(EDGE, "xb", 0.3, [0, 1], 1.0)
    with pytest.raises(InputError, match="mu"):
        contact_force_cone(EDGE, "fb", -1.0, [0, 1], 1.0)
