"""Whole-arm contact systems: FS-cells, jamming, enveloping grasps and force-flow diagrams.

Builds on :mod:`quasistatic` (its cone/LP module and exception types); never the reverse.
"""

from quasistatic.errors import InputError, QuasistaticError, SolverError

__all__ = ["InputError", "QuasistaticError", "SolverError"]
