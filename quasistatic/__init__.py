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
from .part import BUILTIN_PARTS, GEOMETRY_TOL, Edge, Part, builtin_part, load_part, part_from_dict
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
