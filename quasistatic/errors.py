"""Exception hierarchy of the project.

Every error raised on purpose by :mod:`quasistatic` (and by :mod:`fscells`, which reuses these
bases) derives from :class:`QuasistaticError`. Bad input raises :class:`InputError`, a subclass of
:class:`ValueError`, whose message names the field, the value and what was expected, e.g.::

    part.vertices: got 2 vertices, expected at least 3

A solver that fails to return a definitive answer raises :class:`SolverError`, carrying the
solver's own status string; an *infeasible* LP is not an error but a result with a status.
"""

from __future__ import annotations

__all__ = ["QuasistaticError", "InputError", "SolverError", "input_error"]


class QuasistaticError(Exception):
    """Base class of every exception the project raises on purpose."""


class InputError(QuasistaticError, ValueError):
    """Bad input: the message names the field, the value and what was expected."""

    def __init__(self, field: str, value: object, expected: str) -> None:
        self.field = field
        self.value = value
        self.expected = expected
        super().__init__(f"{field}: got {_short(value)}, expected {expected}")


class SolverError(QuasistaticError, RuntimeError):
    """A numerical solver failed to return a definitive answer.

    Attributes
    ----------
    solver:
        Name of the solver ("clarabel", "cvxpy/CLARABEL", ...).
    status:
        The solver's own status string (e.g. ``"NumericalError"``).
    """

    def __init__(self, solver: str, status: str, detail: str = "") -> None:
        self.solver = solver
        self.status = status
        msg = f"{solver} returned status {status!r}"
        super().__init__(msg + (f": {detail}" if detail else ""))


def input_error(field: str, value: object, expected: str) -> InputError:
    """Build an :class:`InputError` (a helper so call sites read ``raise input_error(...)``)."""
    return InputError(field, value, expected)


def _short(value: object, limit: int = 80) -> str:
    text = repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."
