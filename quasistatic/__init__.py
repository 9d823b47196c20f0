"""Planar quasistatic manipulation with Coulomb friction (Zumel's thesis, 1997).

Part geometry, configuration-space wrenches and friction cones, the cone-containment LP module,
Reuleaux centers of rotation, mu_crit, the two-palm cone manipulator, equivalence regions, the
transition graph, planning and homing. Importing the package has no side effects.
"""

from .cone import (
    CONE_TOL,
    PARALLEL_TOL,
    RANK_TOL,
    Cone,
    ConeLP,
    ContainmentResult,
    LPResult,
    PersistentLP,
    contains,
    contains_batch,
    contains_lp,
    solve_lp,
)
from .energy import (
    Equilibria,
    descend,
    energy_pieces,
    equilibria,
    potential_energy,
    resting_node,
)
from .errors import InputError, QuasistaticError, SolverError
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
from .manipulator import ConeManipulator, ContactPose, contact_pose, resting_orientation
from .motions import MotionsResult, feasible_motions
from .mu_crit import (
    MU_CRIT_TOL,
    EdgeMuCrit,
    MuCritTable,
    frictionally_unstable,
    mu_crit,
    mu_crit_table,
)
from .part import BUILTIN_PARTS, GEOMETRY_TOL, Edge, Part, builtin_part, load_part, part_from_dict
from .plan import Plan, PlanStep, plan
from .regions import MotionStep, RegionShadow, decompose, equivalence_regions, in_region, tilt_range
from .reuleaux import MotionClass, PointContact, contact_force_cone, enumerate_motion_classes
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
from .wrench import (
    cone_combination,
    contact_wrench,
    friction_cone_edges,
    gravity_wrench,
    normal_wrench,
    tangent_of,
    tangent_wrench,
)

__all__ = [
    # issue 4 (mechanics): cone manipulator, energy, regions, tilts, execution
    "ConeManipulator",
    "ContactPose",
    "contact_pose",
    "resting_orientation",
    "Equilibria",
    "potential_energy",
    "equilibria",
    "energy_pieces",
    "descend",
    "resting_node",
    "MotionStep",
    "RegionShadow",
    "in_region",
    "tilt_range",
    "equivalence_regions",
    "decompose",
    "ExecutionResult",
    "execute",
    "TiltOutcome",
    "TiltInterval",
    "tilt_outcome",
    "tilt_intervals",
    "critical_openings",
    "circle_arcs",
    "lemma9_outcome",
    "lemma9_intervals",
    # issue 2: centers of rotation, motions, mu_crit
    "PointContact",
    "MotionClass",
    "enumerate_motion_classes",
    "contact_force_cone",
    "MotionsResult",
    "feasible_motions",
    "MU_CRIT_TOL",
    "EdgeMuCrit",
    "MuCritTable",
    "mu_crit",
    "frictionally_unstable",
    "mu_crit_table",
    # errors
    "QuasistaticError",
    "InputError",
    "SolverError",
    # part
    "Part",
    "Edge",
    "BUILTIN_PARTS",
    "GEOMETRY_TOL",
    "builtin_part",
    "load_part",
    "part_from_dict",
    # wrenches
    "contact_wrench",
    "normal_wrench",
    "tangent_wrench",
    "tangent_of",
    "friction_cone_edges",
    "cone_combination",
    "gravity_wrench",
    # cones and LPs
    "CONE_TOL",
    "PARALLEL_TOL",
    "RANK_TOL",
    "ContainmentResult",
    "LPResult",
    "Cone",
    "ConeLP",
    "PersistentLP",
    "contains",
    "contains_lp",
    "contains_batch",
    "solve_lp",
    # transition graph and plans (issue 4)
    "Node",
    "GraphNode",
    "GraphArc",
    "TransitionGraph",
    "transition_graph",
    "theorem12_premise",
    "corollary13_premise",
    "theorem14_premise",
    "theorem15_premise",
    "Plan",
    "PlanStep",
    "plan",
]
