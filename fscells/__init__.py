"""Whole-arm contact systems: FS-cells, jamming, enveloping grasps and force-flow diagrams.

Builds on :mod:`quasistatic` (its cone/LP module and exception types); never the reverse.
"""

from typing import TYPE_CHECKING

from quasistatic._lazy import lazy_exports
from quasistatic.errors import InputError, QuasistaticError, SolverError

if TYPE_CHECKING:
    from .analysis import FSCellReport, analyze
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
    from .system import Contact, ContactSystem, Joint

#: submodule -> the names it re-exports, each imported on first use (PEP 562, see
#: quasistatic._lazy): ``import fscells`` (every CLI call) imports none of them, and sympy (~0.5 s,
#: the symbolic route) only when a symbolic name is used
_LAZY = {
    "analysis": ("FSCellReport", "analyze"),
    "device": (
        "MU_JAM_MAX", "JamAwareHoming", "JamAwarePlan", "SqueezeGraph", "SqueezeResult",
        "SqueezeWalk", "annotate_homing", "jam_aware_home", "jam_aware_plan", "mu_jam", "squeeze",
        "squeeze_configuration", "squeeze_graph", "squeeze_predicate", "squeeze_system",
        "squeeze_walk",
    ),
    "example": ("block_finger_system",),
    "fscell": ("adjugate", "frictionless_fs_cell"),
    "grasp": (
        "AxisBound", "AxisymmetricObject", "EnvelopingGrasp", "ForceFlowDiagram", "ForceFlowPoint",
        "GraspModel", "Hand", "ResultantWrenchSpace", "SlidingResult", "TransitionResult",
        "VirtualPipe", "find_stable_pipe", "force_flow", "force_flow_model", "friction_cone",
        "resultant_wrench_space", "revolute_jacobian", "sliding_condition", "sphere",
        "transition_stability", "tsuzumi", "Contact as GraspContact",
    ),
    "jamming": ("corollary2_no_jam", "jamming_lp"),
    "kinematics": ("admissible_selections", "solve_velocities", "velocity_constraints"),
    "planar": ("LinkEdgeContact", "RevoluteChain", "SurfaceContact", "TipContact", "planar_system"),
    "system": ("Contact", "ContactSystem", "Joint"),
    "block_finger_symbolic": (
        "block_finger_lambdified", "block_finger_symbolic_system", "compare_with_paper",
        "derive_block_finger",
    ),
    "cfunctions": (
        "PassiveSets", "PhysicalCFunctions", "passive_sets", "physical_cfunctions",
        "polynomial_sign_form", "tan_half_angle",
    ),
    "symbolic": (
        "FSCellClassification", "LambdifiedFSCell", "SymbolicContact", "SymbolicSystem",
        "applicable_intensities", "lambdify_fscell", "sliding_velocities",
        "symbolic_jamming_matrix", "with_sliding_from_velocity",
    ),
    "symbolic_planar": ("PlanarContact", "PlanarJoint", "planar_symbolic_system"),
}
__getattr__, __dir__ = lazy_exports(__name__, _LAZY)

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
