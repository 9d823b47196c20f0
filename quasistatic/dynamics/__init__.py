"""Beyond quasistatics: impacts, rotating-palm dynamics, physics execution and robustness.

Builds on :mod:`quasistatic.palms` and the core; nothing below imports this package.
"""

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
]
