"""Part model: hand-computed moments, edge conventions, stability, and every bad-input case."""

import json
import math
import re

import numpy as np
import pytest

from quasistatic import InputError, Part, builtin_part, load_part, part_from_dict


def test_builtin_moments_match_closed_forms():
    # uniform laminae: rectangle rho^2 = (a^2 + b^2) / 12, equilateral triangle s^2 / 12,
    # regular hexagon 5 R^2 / 12 (R = circumradius)
    rect = builtin_part("rectangle-3x2")
    np.testing.assert_allclose(rect.cg, [1.5, 1.0])
    assert rect.radius_of_gyration**2 == pytest.approx(13 / 12)
    sq = builtin_part("square")
    assert sq.radius_of_gyration**2 == pytest.approx(1 / 6)
    tri = builtin_part("triangle")
    np.testing.assert_allclose(tri.cg, [0.5, math.sqrt(3) / 6])
    assert tri.radius_of_gyration**2 == pytest.approx(1 / 12)
    hexa = builtin_part("hexagon")
    np.testing.assert_allclose(hexa.cg, [0.0, 0.0], atol=1e-12)
    assert hexa.radius_of_gyration**2 == pytest.approx(5 / 12)
    assert hexa.edges[0].direction == pytest.approx([1.0, 0.0])  # edge 0 at the bottom


def test_edge_conventions_rectangle():
    rect = builtin_part("rectangle-3x2")
    e0, e1 = rect.edge(0), rect.edge(1)
    assert e0.vertices == (0, 1) and e1.vertices == (1, 2)
    np.testing.assert_allclose(e0.inward_normal, [0.0, 1.0])
    np.testing.assert_allclose(e1.inward_normal, [-1.0, 0.0])
    assert (e0.foot, e0.height, e0.length) == pytest.approx((1.5, 1.0, 3.0))
    assert (e1.foot, e1.height, e1.length) == pytest.approx((1.0, 1.5, 2.0))
    assert rect.stable_edges == (0, 1, 2, 3)


def test_hull_skips_a_reflex_vertex_and_keeps_input_indices():
    # a notch at vertex 3: the hull has 4 vertices, edge 2 joins input vertices 2 and 4
    part = Part.create([[0, 0], [4, 0], [4, 3], [2, 2], [0, 3]])
    assert part.hull_indices == (0, 1, 2, 4)
    assert [e.vertices for e in part.edges] == [(0, 1), (1, 2), (2, 4), (4, 0)]


def test_unstable_edge_and_cg_on_a_vertex_vertical():
    # triangle (0,0), (1,0), (3,1): centroid (4/3, 1/3) lies beyond edge 0's end
    part = Part.create([[0, 0], [1, 0], [3, 1]])
    assert not part.edge(0).stable and part.edge(0).foot == pytest.approx(4 / 3)
    # CG exactly above vertex 0 (foot at the edge's end): not strictly inside -> not stable
    quad = Part.create([[0, 0], [2, 0], [2, 1], [-1, 1]], cg=[0.0, 0.5])
    assert quad.edge(0).foot == pytest.approx(0.0, abs=1e-12) and not quad.edge(0).stable


def test_transformed_and_mirrored():
    rect = builtin_part("rectangle-3x2")
    moved = rect.transformed(0.7, (2.0, -1.0), 2.0)
    assert moved.radius_of_gyration == pytest.approx(2 * rect.radius_of_gyration)
    for a, b in zip(rect.edges, moved.edges, strict=True):
        assert b.foot == pytest.approx(2 * a.foot) and b.height == pytest.approx(2 * a.height)
    mir = rect.mirrored()
    np.testing.assert_allclose(mir.cg, [-1.5, 1.0])
    # mirror edge with vertices (n-1-b, n-1-a) has the original's foot measured from the other end
    n = len(rect.vertices)
    for e in rect.edges:
        a, b = e.vertices
        m = next(f for f in mir.edges if f.vertices == (n - 1 - b, n - 1 - a))
        assert m.foot == pytest.approx(e.length - e.foot)


def _json_file(tmp_path, doc, name="p.json"):
    path = tmp_path / name
    path.write_text(doc if isinstance(doc, str) else json.dumps(doc))
    return str(path)


BAD_PARTS = [
    ({"vertices": [[0, 0], [1, 0]]}, "part.vertices", "at least 3 vertices"),
    ({"vertices": [[0, 0], [0, 1], [1, 0]]}, "part.vertices", "counterclockwise"),
    ({"vertices": [[0, 0], [1, 0], [2, 0]]}, "part.vertices", "non-zero area"),
    ({"vertices": [[0, 0], [1, 0], [1, 0], [0, 1]]}, "part.vertices", "distinct vertices"),
    ({"vertices": [[0, 0], [1, 0], [0, 1]], "cg": [2, 2]}, "part.cg", "strictly inside"),
    ({"vertices": [[0, 0], [1, 1], [1, 0], [0, 1]]}, "part.vertices", "simple polygon"),
    ({"vertices": [[0, 0], [1, 0], [0, 1]], "radius_of_gyration": -1}, "part.radius_of_gyration",
     "> 0"),
    ({"vertices": [[0, 0], [1, 0], [0, 1]], "radius_of_gyration": float("inf")},
     "part.radius_of_gyration", "a finite number"),
    ({"name": 5, "vertices": [[0, 0], [1, 0], [0, 1]]}, "part.name", "a string"),
    ({"vertices": [[0, 0], [1, 0], [0, 1]], "cg": "ab"}, "part.cg", "a finite point"),
    ({"vertices": [[0, 0], [1, 0], [0, 1]], "cg": [0.2, "a"]}, "part.cg", "a finite point"),
]


@pytest.mark.parametrize("doc,field,expected", BAD_PARTS)
def test_bad_parts_raise_input_error(tmp_path, doc, field, expected):
    with pytest.raises(InputError) as err:
        part_from_dict(doc)
    assert err.value.field == field and expected in str(err.value)
    assert isinstance(err.value, ValueError)
    with pytest.raises(InputError, match=expected):
        load_part(_json_file(tmp_path, doc))


def test_unknown_builtin_malformed_json_and_edge_range(tmp_path):
    with pytest.raises(InputError, match="built-in part name"):
        load_part("no-such-part")
    with pytest.raises(InputError, match="invalid JSON"):
        load_part(_json_file(tmp_path, '{"vertices": [[0, 0], [1, 0]', "bad.json"))
    with pytest.raises(InputError, match="JSON object"):
        load_part(_json_file(tmp_path, "[1, 2, 3]", "list.json"))
    part = builtin_part("square")
    pattern = r"edge: got .*expected an integer edge index in \[0, 3\]"
    for bad in (4, -1, 1.5, True, "0"):
        with pytest.raises(InputError, match=pattern):
            part.edge(bad)


def test_part_file_round_trip(tmp_path):
    doc = {"name": "kite", "vertices": [[0, 0], [2, -1], [4, 0], [2, 3]], "cg": [2.0, 0.5],
           "radius_of_gyration": 1.25}
    part = load_part(_json_file(tmp_path, doc))
    assert part.name == "kite" and part.radius_of_gyration == 1.25
    np.testing.assert_allclose(part.cg, [2.0, 0.5])


#: Relative accuracy expected of the moments of a part far from the origin: its coordinates carry
#: ~1e-16 * offset of round-off, i.e. ~1e-10 of the size at size 1e-3, offset 1e3 (measured
#: ~3e-12); 1e-6 leaves room, and the old origin-based sums were off by O(1) there.
FAR_PART_RTOL = 1e-6


@pytest.mark.parametrize("size,offset", [(1e-3, 1e3), (1.0, 1e8), (1e-60, 0.0), (1e60, 0.0)])
def test_moments_of_small_parts_far_from_the_origin(size, offset):
    """A 3x2 rectangle of any size anywhere: CG at its middle, rho^2 = 13/12 size^2 (hand
    values, as for the built-in). The shoelace sums about the world origin used to cancel: size
    1e-3 at 1e3 put the centroid outside the hull, size 1 at 1e8 gave a negative rho^2."""
    rect = np.array([[0, 0], [3, 0], [3, 2], [0, 2]]) * size + offset
    part = Part.create(rect)
    np.testing.assert_allclose((part.cg - offset) / size, [1.5, 1.0], rtol=FAR_PART_RTOL)
    assert (part.radius_of_gyration / size) ** 2 == pytest.approx(13 / 12, rel=FAR_PART_RTOL)
    assert [e.stable for e in part.edges] == [True] * 4


@pytest.mark.parametrize("size", [1e-80, 1e75, 1e200])
def test_sizes_outside_double_range_are_input_errors(size):
    from quasistatic.part import COORDINATE_LIMIT

    with pytest.raises(InputError, match=re.escape(f"within +-{COORDINATE_LIMIT:g}")):
        Part.create(np.array([[0, 0], [3, 0], [3, 2], [0, 2]]) * size)
