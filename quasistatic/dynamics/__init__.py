"""Beyond quasistatics: impacts, rotating-palm dynamics, physics execution and robustness.

Builds on :mod:`quasistatic.palms` and the core; nothing below imports this package. The
physics engine (mujoco, the ``[sim]`` extra) is imported only when a simulation runs.
"""

from typing import TYPE_CHECKING

from .._lazy import lazy_exports

if TYPE_CHECKING:
    from .impact import (
        EscapeResult,
        ImpactResult,
        cspace_normal,
        escape_test,
        impact_angle,
        kinetic_energy_ratio,
        part_impact,
        symbolic_impulse,
        tumble_barrier,
        vertex_impact,
    )
    from .physics import PhysicsResult, PhysicsStep, simulate_sequence
    from .robustness import (
        DeviceErrors,
        RobustnessLevel,
        RobustnessResult,
        plot_study,
        robustness_study,
        wilson_interval,
    )
    from .rotating_palm import (
        THESIS_GRAVITY,
        TRANSFER_MODELS,
        WORKED_EXAMPLE,
        HingeTransfer,
        PalmPhase,
        RotatingPalmResult,
        hinge_transfer_speed,
        rotating_palm,
        worked_example,
    )
    from .sequence import MotionSequence, load_sequence, sequence_from_dict, sequence_from_plan
    from .speed_limit import (
        SPEED_TOL,
        SpeedLimit,
        StepCheck,
        max_palm_speed,
        speed_limit_table,
        tilt_step_holds,
    )

#: submodule -> the names it re-exports, each imported on first use (PEP 562, see
#: quasistatic._lazy): ``import quasistatic.dynamics`` imports none of them
_LAZY = {
    "impact": (
        "EscapeResult", "ImpactResult", "cspace_normal", "escape_test", "impact_angle",
        "kinetic_energy_ratio", "part_impact", "symbolic_impulse", "tumble_barrier",
        "vertex_impact",
    ),
    "physics": ("PhysicsResult", "PhysicsStep", "simulate_sequence"),
    "robustness": (
        "DeviceErrors", "RobustnessLevel", "RobustnessResult", "plot_study", "robustness_study",
        "wilson_interval",
    ),
    "rotating_palm": (
        "THESIS_GRAVITY", "TRANSFER_MODELS", "WORKED_EXAMPLE", "HingeTransfer", "PalmPhase",
        "RotatingPalmResult", "hinge_transfer_speed", "rotating_palm", "worked_example",
    ),
    "sequence": ("MotionSequence", "load_sequence", "sequence_from_dict", "sequence_from_plan"),
    "speed_limit": (
        "SPEED_TOL", "SpeedLimit", "StepCheck", "max_palm_speed", "speed_limit_table",
        "tilt_step_holds",
    ),
}
__getattr__, __dir__ = lazy_exports(__name__, _LAZY)

__all__: list[str] = [
    # impacts (quasistatic.dynamics.impact)
    "ImpactResult",
    "EscapeResult",
    "cspace_normal",
    "vertex_impact",
    "part_impact",
    "impact_angle",
    "kinetic_energy_ratio",
    "tumble_barrier",
    "escape_test",
    "symbolic_impulse",
    # a point mass on the rotating palms (quasistatic.dynamics.rotating_palm)
    "THESIS_GRAVITY",
    "TRANSFER_MODELS",
    "WORKED_EXAMPLE",
    "PalmPhase",
    "HingeTransfer",
    "RotatingPalmResult",
    "hinge_transfer_speed",
    "rotating_palm",
    "worked_example",
    # the palm-speed limit of a tilt step (quasistatic.dynamics.speed_limit)
    "SPEED_TOL",
    "StepCheck",
    "SpeedLimit",
    "tilt_step_holds",
    "max_palm_speed",
    "speed_limit_table",
    # palm motion sequences and their MuJoCo execution
    "MotionSequence",
    "load_sequence",
    "sequence_from_dict",
    "sequence_from_plan",
    "PhysicsResult",
    "PhysicsStep",
    "simulate_sequence",
    # Monte Carlo robustness studies (dask and tqdm imported when a study runs)
    "DeviceErrors",
    "RobustnessLevel",
    "RobustnessResult",
    "robustness_study",
    "wilson_interval",
    "plot_study",
]
