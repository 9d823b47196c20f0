"""Beyond quasistatics: impacts, rotating-palm dynamics, physics execution and robustness.

Builds on :mod:`quasistatic.palms` and the core; nothing below imports this package.
"""

__all__: list[str] = []
