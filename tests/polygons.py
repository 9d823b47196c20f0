"""The seeded random parts of the tests: :mod:`quasistatic.palms.sampling` (re-exported)."""

from quasistatic.palms.sampling import random_controls, random_part, random_polygon

__all__ = ["random_part", "random_polygon", "random_controls"]
