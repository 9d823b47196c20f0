"""Pictures: files written (exist, non-empty), atomically; the snapshot geometry is right."""

from __future__ import annotations

import math
import os
import sys

import numpy as np
import pytest

from quasistatic.palms.graph import Node, transition_graph
from quasistatic.palms.plan import plan
from quasistatic.palms.plot import (
    palm_directions,
    plan_snapshots,
    plot_graph,
    plot_plan,
    plot_potential,
    plot_region_shadows,
    resting_pose,
)
from quasistatic.part import builtin_part

pytest.importorskip("matplotlib")


def _written(path) -> bool:
    return os.path.isfile(path) and os.path.getsize(path) > 1000


def test_importing_plot_does_not_import_matplotlib():
    import subprocess

    code = ("import sys, quasistatic.palms.plot, quasistatic.palms.graph, quasistatic.palms.plan;"
            "print('matplotlib' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         cwd=os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    assert out.stdout.strip() == "False"


def test_plot_graph_png_and_svg(tmp_path):
    g = transition_graph(builtin_part("triangle"), sliding_transfer=True)
    for name in ("g.png", "g.svg"):
        plot_graph(g, str(tmp_path / name))
        assert _written(tmp_path / name)
    assert not [p for p in os.listdir(tmp_path) if p.startswith(".tmp-")]


def test_plot_plan_strip(tmp_path):
    rect = builtin_part("rectangle-3x2")
    p = plan(rect, "0:left", "3:left")
    out = tmp_path / "plan.png"
    plot_plan(rect, p, str(out))
    assert _written(out)
    snaps = plan_snapshots(rect, p)
    assert len(snaps) == len(p.steps) + 1 and snaps[-1][0] == Node(3, "left")


def test_plot_plan_refuses_a_missing_plan(tmp_path):
    tri = builtin_part("triangle")
    p = plan(tri, "0:left", "0:right", sliding_transfer=False)
    with pytest.raises(ValueError):
        plot_plan(tri, p, str(tmp_path / "x.png"))
    assert not os.path.exists(tmp_path / "x.png")


def test_plot_potential_and_shadows(tmp_path):
    sq = builtin_part("square")
    plot_potential(sq, math.pi / 3, 0.0, str(tmp_path / "u.png"), samples=181)
    plot_region_shadows(sq, str(tmp_path / "s.png"), resolution=24)
    assert _written(tmp_path / "u.png") and _written(tmp_path / "s.png")


def test_plot_into_missing_directory_is_a_one_line_error(tmp_path):
    g = transition_graph(builtin_part("square"))
    with pytest.raises(ValueError, match="does not exist"):
        plot_graph(g, str(tmp_path / "nope" / "g.png"))


def test_resting_pose_geometry():
    """Left palm horizontal (beta = (pi - phi)/2): the resting edge lies on y = 0, the part
    above it, touching the right palm."""
    sq = builtin_part("square")
    phi = math.pi / 2
    u_l, u_r = palm_directions(phi, (math.pi - phi) / 2)
    assert np.allclose(u_l, [-1, 0]) and np.allclose(u_r, [0, 1])
    poly = resting_pose(sq, Node(0, "left"), phi, (math.pi - phi) / 2)
    assert np.allclose(np.sort(poly[:, 1]), [0, 0, 1, 1])
    assert np.isclose(poly[:, 0].max(), 0.0)  # touching the vertical right palm x = 0
    # right palm horizontal, mirrored
    poly_r = resting_pose(sq, Node(2, "right"), phi, -(math.pi - phi) / 2)
    assert np.allclose(np.sort(poly_r[:, 1]), [0, 0, 1, 1]) and np.isclose(poly_r[:, 0].min(), 0)


def _legend(fig) -> list[str]:
    return [t.get_text() for t in fig.axes[0].get_legend().get_texts()]


def test_graph_figure_legend_marks_sliding_transfers_and_unstable_states():
    from quasistatic.palms.plot import graph_figure

    rect = builtin_part("rectangle-3x2")
    g = transition_graph(rect, mu=0.7)  # mu_crit 0.667 on edges 1 and 3: those 4 states roll
    fig = graph_figure(g)
    legend = _legend(fig)
    assert "sliding transfer across the hinge" in legend
    assert "frictionally unstable at mu = 0.7 (4 of 8)" in legend
    rings = [c.get_edgecolor()[0].tolist() for c in fig.axes[0].collections]
    assert sum(r[:3] == [1.0, 0.0, 0.0] for r in rings) == 4  # red rings: the unstable states
    # no mu: no frictional marking; no sliding transfers: no dashed-arc entry
    legend = _legend(graph_figure(transition_graph(rect, sliding_transfer=False)))
    assert not any("frictionally" in t or "sliding" in t for t in legend)


def test_graph_figure_opening_labels_do_not_overlap():
    from quasistatic.palms.plot import LABEL_SPACING, graph_figure

    # Fig. 7.7: each arc has a reverse partner; both were labelled at the same place before
    g = transition_graph(builtin_part("triangle"), sliding_transfer=False)
    texts = [t for t in graph_figure(g).axes[0].texts if "-" in t.get_text()]
    assert len(texts) == len(g.arcs)
    pts = [t.get_position() for t in texts]
    dx, dy = LABEL_SPACING
    for i in range(len(pts)):
        for j in range(i):
            assert abs(pts[i][0] - pts[j][0]) >= dx or abs(pts[i][1] - pts[j][1]) >= dy
