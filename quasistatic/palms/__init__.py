"""The two-palm device of the thesis: a part between two one-degree-of-freedom palms.

The cone manipulator and its contact poses, the potential energy U(theta) and its equilibria,
equivalence regions, pure tilts and their outcomes, the frictionless executor, the transition
graph, plans and their pictures. Builds on the core of :mod:`quasistatic` (part, wrench, cone,
mu_crit); never on :mod:`quasistatic.dynamics`.
"""

from typing import TYPE_CHECKING

from .._lazy import lazy_exports

if TYPE_CHECKING:
    from .energy import (
        Equilibria,
        descend,
        energy_pieces,
        equilibria,
        potential_energy,
        resting_node,
    )
    from .graph import (
        GraphArc,
        GraphNode,
        Node,
        TransitionGraph,
        corollary13_premise,
        theorem12_premise,
        theorem14_premise,
        theorem15_premise,
        transition_graph,
    )
    from .homing import HomingMotion, HomingSequence, home, motion_set, outcome_tables
    from .manipulator import ConeManipulator, ContactPose, contact_pose, resting_orientation
    from .partition import tilt_partition
    from .plan import Plan, PlanStep, plan
    from .regions import (
        MotionStep,
        RegionShadow,
        decompose,
        equivalence_regions,
        in_region,
        tilt_range,
    )
    from .simulate import ExecutionResult, execute
    from .tilt import (
        TiltInterval,
        TiltOutcome,
        circle_arcs,
        critical_openings,
        lemma9_intervals,
        lemma9_outcome,
        tilt_intervals,
        tilt_outcome,
    )

#: submodule -> the names it re-exports, each imported on first use (PEP 562, see
#: quasistatic._lazy): ``import quasistatic.palms`` imports none of them
_LAZY = {
    "energy": (
        "Equilibria", "descend", "energy_pieces", "equilibria", "potential_energy", "resting_node",
    ),
    "graph": (
        "GraphArc", "GraphNode", "Node", "TransitionGraph", "corollary13_premise",
        "theorem12_premise", "theorem14_premise", "theorem15_premise", "transition_graph",
    ),
    "homing": ("HomingMotion", "HomingSequence", "home", "motion_set", "outcome_tables"),
    "manipulator": ("ConeManipulator", "ContactPose", "contact_pose", "resting_orientation"),
    "partition": ("tilt_partition",),
    "plan": ("Plan", "PlanStep", "plan"),
    "regions": (
        "MotionStep", "RegionShadow", "decompose", "equivalence_regions", "in_region",
        "tilt_range",
    ),
    "simulate": ("ExecutionResult", "execute"),
    "tilt": (
        "TiltInterval", "TiltOutcome", "circle_arcs", "critical_openings", "lemma9_intervals",
        "lemma9_outcome", "tilt_intervals", "tilt_outcome",
    ),
}
__getattr__, __dir__ = lazy_exports(__name__, _LAZY)

__all__ = [
    "Equilibria",
    "descend",
    "energy_pieces",
    "equilibria",
    "potential_energy",
    "resting_node",
    "GraphArc",
    "GraphNode",
    "Node",
    "TransitionGraph",
    "corollary13_premise",
    "theorem12_premise",
    "theorem14_premise",
    "theorem15_premise",
    "transition_graph",
    "HomingMotion",
    "HomingSequence",
    "home",
    "motion_set",
    "outcome_tables",
    "ConeManipulator",
    "ContactPose",
    "contact_pose",
    "resting_orientation",
    "tilt_partition",
    "Plan",
    "PlanStep",
    "plan",
    "MotionStep",
    "RegionShadow",
    "decompose",
    "equivalence_regions",
    "in_region",
    "tilt_range",
    "ExecutionResult",
    "execute",
    "TiltInterval",
    "TiltOutcome",
    "circle_arcs",
    "critical_openings",
    "lemma9_intervals",
    "lemma9_outcome",
    "tilt_intervals",
    "tilt_outcome",
]
