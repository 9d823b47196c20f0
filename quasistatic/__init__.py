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
from .errors import InputError, QuasistaticError, SolverError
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
from .reuleaux import MotionClass, PointContact, contact_force_cone, enumerate_motion_classes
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
]
