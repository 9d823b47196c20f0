"""fscells on the two-palm device: each squeeze of ``quasistatic.palms`` as an FS-cell contact
system, mu_jam derived in sympy (imported on first use), jam-aware plans and graph annotations.

Modules: :mod:`~fscells.device.squeeze` (the configuration, its system, the verdict),
:mod:`~fscells.device.mu_jam` (the symbolic derivation, lambdified), :mod:`~fscells.device.annotate`
(squeeze walks, the plan predicate, graph annotations), :mod:`~fscells.device.homing` (homing
sequences: annotation and jam-aware search), :mod:`~fscells.device.plot` (matplotlib).
Derivation and mapping to the FS-cell paper's Fig. 4: ``notes/squeeze-jamming.md``.
"""

from typing import TYPE_CHECKING

from quasistatic._lazy import lazy_exports

if TYPE_CHECKING:
    from .annotate import (
        BaselineShape,
        JamAwarePlan,
        NodeSqueeze,
        SqueezeGraph,
        SqueezeWalk,
        annotate_plan,
        baseline_shape,
        jam_aware_plan,
        jam_openings,
        node_squeeze,
        squeeze_graph,
        squeeze_predicate,
        squeeze_walk,
    )
    from .homing import JamAwareHoming, annotate_homing, homing_squeezed_states, jam_aware_home
    from .mu_jam import classify, mu_jam, mu_jam_batch, squeeze_derivation
    from .plot import plot_squeeze_graph
    from .squeeze import (
        MU_JAM_MAX,
        SqueezeConfiguration,
        SqueezeContact,
        SqueezeResult,
        squeeze,
        squeeze_configuration,
        squeeze_system,
    )

#: submodule -> the names it re-exports, each imported on first use (PEP 562, see
#: quasistatic._lazy): ``import fscells.device`` imports none of them
_LAZY = {
    "annotate": (
        "BaselineShape", "JamAwarePlan", "NodeSqueeze", "SqueezeGraph", "SqueezeWalk",
        "annotate_plan", "baseline_shape", "jam_aware_plan", "jam_openings", "node_squeeze",
        "squeeze_graph", "squeeze_predicate", "squeeze_walk",
    ),
    "homing": ("JamAwareHoming", "annotate_homing", "homing_squeezed_states", "jam_aware_home"),
    "mu_jam": ("classify", "mu_jam", "mu_jam_batch", "squeeze_derivation"),
    "plot": ("plot_squeeze_graph",),
    "squeeze": (
        "MU_JAM_MAX", "SqueezeConfiguration", "SqueezeContact", "SqueezeResult", "squeeze",
        "squeeze_configuration", "squeeze_system",
    ),
}
__getattr__, __dir__ = lazy_exports(__name__, _LAZY)

__all__ = [
    "MU_JAM_MAX", "SqueezeContact", "SqueezeConfiguration", "SqueezeResult",
    "squeeze_configuration", "squeeze_system", "squeeze", "squeeze_derivation", "classify",
    "mu_jam", "mu_jam_batch", "BaselineShape", "baseline_shape", "SqueezeWalk", "squeeze_walk",
    "squeeze_predicate", "jam_openings", "annotate_plan", "JamAwarePlan", "jam_aware_plan",
    "NodeSqueeze", "node_squeeze",
    "SqueezeGraph", "squeeze_graph", "plot_squeeze_graph",
    "homing_squeezed_states", "annotate_homing", "JamAwareHoming", "jam_aware_home",
]
