"""Whole-arm contact systems: FS-cells, jamming, enveloping grasps and force-flow diagrams.

Builds on :mod:`quasistatic` (its cone/LP module and exception types); never the reverse.
"""

from quasistatic.errors import InputError, QuasistaticError, SolverError

# issue 3 (numeric FS-cells and jamming)
from .analysis import FSCellReport, analyze
from .example import block_finger_system
from .fscell import adjugate, frictionless_fs_cell
from .jamming import corollary2_no_jam, jamming_lp
from .kinematics import admissible_selections, solve_velocities, velocity_constraints
from .planar import LinkEdgeContact, RevoluteChain, SurfaceContact, TipContact, planar_system
from .system import Contact, ContactSystem, Joint

__all__ = ["InputError", "QuasistaticError", "SolverError",
    # issue 3 (numeric FS-cells and jamming)
    "Contact", "Joint", "ContactSystem", "RevoluteChain", "SurfaceContact", "TipContact",
    "LinkEdgeContact", "planar_system", "block_finger_system", "velocity_constraints",
    "solve_velocities", "admissible_selections", "adjugate", "frictionless_fs_cell",
    "jamming_lp", "corollary2_no_jam", "FSCellReport", "analyze",
]
