"""Whole-arm contact systems: FS-cells, jamming, enveloping grasps and force-flow diagrams.

Builds on :mod:`quasistatic` (its cone/LP module and exception types); never the reverse.
"""

import importlib
from typing import TYPE_CHECKING, Any

from quasistatic.errors import InputError, QuasistaticError, SolverError

# FS-cells and jamming (numeric route)
from .analysis import FSCellReport, analyze
from .device import (
    MU_JAM_MAX,
    JamAwareHoming,
    JamAwarePlan,
    SqueezeGraph,
    SqueezeResult,
    SqueezeWalk,
    annotate_homing,
    jam_aware_home,
    jam_aware_plan,
    mu_jam,
    squeeze,
    squeeze_configuration,
    squeeze_graph,
    squeeze_predicate,
    squeeze_system,
    squeeze_walk,
)
from .example import block_finger_system
from .fscell import adjugate, frictionless_fs_cell
from .grasp import (
    AxisBound,
    AxisymmetricObject,
    EnvelopingGrasp,
    ForceFlowDiagram,
    ForceFlowPoint,
    GraspModel,
    Hand,
    ResultantWrenchSpace,
    SlidingResult,
    TransitionResult,
    VirtualPipe,
    find_stable_pipe,
    force_flow,
    force_flow_model,
    friction_cone,
    resultant_wrench_space,
    revolute_jacobian,
    sliding_condition,
    sphere,
    transition_stability,
    tsuzumi,
)
from .grasp import Contact as GraspContact
from .jamming import corollary2_no_jam, jamming_lp
from .kinematics import admissible_selections, solve_velocities, velocity_constraints
from .planar import LinkEdgeContact, RevoluteChain, SurfaceContact, TipContact, planar_system
from .system import Contact, ContactSystem, Joint

# The symbolic route (sympy derivations, lambdified) is imported on first use through the
# module ``__getattr__`` below, so that ``import fscells`` (and every CLI call) does not import
# sympy (~0.5 s); ``from fscells import X`` and ``fscells.X`` work as before for these names.
if TYPE_CHECKING:
    from .block_finger_symbolic import (
        block_finger_lambdified,
        block_finger_symbolic_system,
        compare_with_paper,
        derive_block_finger,
    )
    from .cfunctions import (
        PassiveSets,
        PhysicalCFunctions,
        passive_sets,
        physical_cfunctions,
        polynomial_sign_form,
        tan_half_angle,
    )
    from .symbolic import (
        FSCellClassification,
        LambdifiedFSCell,
        SymbolicContact,
        SymbolicSystem,
        applicable_intensities,
        lambdify_fscell,
        sliding_velocities,
        symbolic_jamming_matrix,
        with_sliding_from_velocity,
    )
    from .symbolic_planar import PlanarContact, PlanarJoint, planar_symbolic_system

#: name -> submodule of the lazily imported symbolic names
_LAZY = {
    "block_finger_lambdified": "block_finger_symbolic",
    "block_finger_symbolic_system": "block_finger_symbolic",
    "compare_with_paper": "block_finger_symbolic",
    "derive_block_finger": "block_finger_symbolic",
    "PassiveSets": "cfunctions",
    "PhysicalCFunctions": "cfunctions",
    "passive_sets": "cfunctions",
    "physical_cfunctions": "cfunctions",
    "polynomial_sign_form": "cfunctions",
    "tan_half_angle": "cfunctions",
    "FSCellClassification": "symbolic",
    "LambdifiedFSCell": "symbolic",
    "SymbolicContact": "symbolic",
    "SymbolicSystem": "symbolic",
    "applicable_intensities": "symbolic",
    "lambdify_fscell": "symbolic",
    "sliding_velocities": "symbolic",
    "symbolic_jamming_matrix": "symbolic",
    "with_sliding_from_velocity": "symbolic",
    "PlanarContact": "symbolic_planar",
    "PlanarJoint": "symbolic_planar",
    "planar_symbolic_system": "symbolic_planar",
}


def __getattr__(name: str) -> Any:
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(f".{module}", __name__), name)
    globals()[name] = value  # later look-ups bypass __getattr__
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_LAZY))


__all__ = ["InputError", "QuasistaticError", "SolverError",
    # FS-cells and jamming (numeric route)
    "Contact", "Joint", "ContactSystem", "RevoluteChain", "SurfaceContact", "TipContact",
    "LinkEdgeContact", "planar_system", "block_finger_system", "velocity_constraints",
    "solve_velocities", "admissible_selections", "adjugate", "frictionless_fs_cell",
    "jamming_lp", "corollary2_no_jam", "FSCellReport", "analyze",
    # the two-palm device: squeezes, mu_jam (sympy on first use), jam-aware plans, graph
    "MU_JAM_MAX", "squeeze_configuration", "squeeze_system", "squeeze", "SqueezeResult",
    "mu_jam", "squeeze_walk", "SqueezeWalk", "squeeze_predicate", "jam_aware_plan",
    "JamAwarePlan", "squeeze_graph", "SqueezeGraph", "annotate_homing", "jam_aware_home",
    "JamAwareHoming",
    # FS-cells and jamming (symbolic route)
    "SymbolicContact", "SymbolicSystem", "applicable_intensities", "symbolic_jamming_matrix",
    "sliding_velocities", "with_sliding_from_velocity", "lambdify_fscell", "LambdifiedFSCell",
    "FSCellClassification", "PlanarContact", "PlanarJoint", "planar_symbolic_system",
    "physical_cfunctions", "PhysicalCFunctions", "passive_sets", "PassiveSets", "tan_half_angle",
    "polynomial_sign_form", "block_finger_symbolic_system", "block_finger_lambdified",
    "derive_block_finger", "compare_with_paper",
    # enveloping grasps (fscells.grasp): sliding, transition stability, force-flow diagrams
    "GraspContact", "Hand", "friction_cone", "revolute_jacobian", "AxisBound", "SlidingResult",
    "ResultantWrenchSpace", "sliding_condition", "resultant_wrench_space", "GraspModel",
    "VirtualPipe", "TransitionResult", "transition_stability", "find_stable_pipe",
    "AxisymmetricObject", "EnvelopingGrasp", "sphere", "tsuzumi", "ForceFlowDiagram",
    "ForceFlowPoint", "force_flow", "force_flow_model",
]
