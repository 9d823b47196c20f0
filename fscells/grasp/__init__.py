"""Enveloping grasps: sliding under constant joint torques, transition stability, force flow.

The multi-fingered hand model (tau = J^T V lambda with polyhedral friction cones), the resultant
wrench space and Theorem 1's bounds, the virtual pipe of transition stability, axisymmetric
objects (sphere, tsuzumi) and force-flow diagrams with their pictures. Builds on the core of
:mod:`quasistatic`; never imports the FS-cell modules of :mod:`fscells`.
"""

from typing import TYPE_CHECKING

from quasistatic._lazy import lazy_exports

if TYPE_CHECKING:
    from .envelope import AxisymmetricObject, EnvelopingGrasp, sphere, tsuzumi
    from .forceflow import ForceFlowDiagram, ForceFlowPoint, force_flow, force_flow_model
    from .grasp import Contact, Hand, friction_cone, revolute_jacobian
    from .sliding import (
        AxisBound,
        ResultantWrenchSpace,
        SlidingResult,
        resultant_wrench_space,
        sliding_condition,
    )
    from .transition import (
        GraspModel,
        TransitionResult,
        VirtualPipe,
        find_stable_pipe,
        transition_stability,
    )

#: submodule -> the names it re-exports, each imported on first use (PEP 562, see
#: quasistatic._lazy): ``import fscells.grasp`` imports none of them
_LAZY = {
    "envelope": ("AxisymmetricObject", "EnvelopingGrasp", "sphere", "tsuzumi"),
    "forceflow": ("ForceFlowDiagram", "ForceFlowPoint", "force_flow", "force_flow_model"),
    "grasp": ("Contact", "Hand", "friction_cone", "revolute_jacobian"),
    "sliding": (
        "AxisBound", "ResultantWrenchSpace", "SlidingResult", "resultant_wrench_space",
        "sliding_condition",
    ),
    "transition": (
        "GraspModel", "TransitionResult", "VirtualPipe", "find_stable_pipe",
        "transition_stability",
    ),
}
__getattr__, __dir__ = lazy_exports(__name__, _LAZY)

__all__ = [
    "Contact",
    "AxisymmetricObject",
    "EnvelopingGrasp",
    "sphere",
    "tsuzumi",
    "ForceFlowDiagram",
    "ForceFlowPoint",
    "force_flow",
    "force_flow_model",
    "Hand",
    "friction_cone",
    "revolute_jacobian",
    "AxisBound",
    "ResultantWrenchSpace",
    "SlidingResult",
    "resultant_wrench_space",
    "sliding_condition",
    "GraspModel",
    "TransitionResult",
    "VirtualPipe",
    "find_stable_pipe",
    "transition_stability",
]
