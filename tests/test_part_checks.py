"""Every public entry point that takes a part refuses anything else with one message."""

from __future__ import annotations

import pytest

from fscells.device.annotate import baseline_shape
from fscells.device.homing import jam_aware_home
from fscells.device.squeeze import squeeze_configuration
from quasistatic import InputError, builtin_part, require_part
from quasistatic.dynamics.impact import part_impact
from quasistatic.motions import feasible_motions
from quasistatic.mu_crit import mu_crit, mu_crit_table
from quasistatic.palms.graph import lemma9_differences, transition_graph
from quasistatic.palms.homing import home, outcome_tables, power_set_graph
from quasistatic.palms.plan import plan
from quasistatic.palms.tilt import check_stable_edge

#: A triangle's vertices: part-like data that is not a Part.
NOT_A_PART = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]

CALLS = {
    "mu_crit": lambda p: mu_crit(p, 0, "left"),
    "mu_crit_table": lambda p: mu_crit_table(p, [0.5]),
    "feasible_motions": lambda p: feasible_motions(p, 0, 0.1, 0.5),
    "transition_graph": lambda p: transition_graph(p),
    "lemma9_differences": lambda p: lemma9_differences(p),
    "plan": lambda p: plan(p, "0:left", "1:any"),
    "outcome_tables": lambda p: outcome_tables(p),
    "home": lambda p: home(p),
    "power_set_graph": lambda p: power_set_graph(p),
    "check_stable_edge": lambda p: check_stable_edge(p, 0),
    "part_impact": lambda p: part_impact(p, [0.0, 0.0], [0.0, 1.0], [0.0, -1.0, 0.0], 0.5),
    "baseline_shape": lambda p: baseline_shape(p, 0, "left"),
    "squeeze_configuration": lambda p: squeeze_configuration(p, 0, "left", 1.0),
    "jam_aware_home": lambda p: jam_aware_home(p, mu=0.5),
}


@pytest.mark.parametrize("name", sorted(CALLS))
def test_a_non_part_is_refused_with_the_field_and_its_type(name: str) -> None:
    with pytest.raises(InputError, match=r"^part: got 'list', expected a quasistatic\.Part$"):
        CALLS[name](NOT_A_PART)


def test_require_part_returns_the_part_itself() -> None:
    part = builtin_part("rectangle-3x2")
    assert require_part(part) is part
    with pytest.raises(InputError, match=r"^shape: got 'dict'"):
        require_part({"vertices": NOT_A_PART}, "shape")
