"""Strict conversion of user-supplied numbers (JSON documents, Python arguments) to floats.

JSON strings, booleans and ``null`` are not numbers: ``np.asarray(["1", True], dtype=float)``
would silently read them as ``1.0``. The functions here accept only ints and floats (Python or
numpy; never ``bool``), nested in lists/tuples or numpy arrays, and turn everything that cannot be
computed with -- ``10**400`` (no double holds it), inf, nan, magnitudes beyond ``limit``, arrays
nested past :data:`MAX_NESTING` -- into an :class:`~quasistatic.errors.InputError` naming the
field, never an ``OverflowError``/``TypeError``/``RecursionError``.

>>> real_array([[0, 1], [2.5, 3]], "part.vertices", "a list of [x, y] number pairs").tolist()
[[0.0, 1.0], [2.5, 3.0]]
>>> try:
...     real_array([[0, "1"]], "part.vertices", "[x, y] pairs")
... except InputError as err:
...     print(err)
part.vertices: got [[0, '1']], expected [x, y] pairs (a string is not a number)
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .errors import InputError

__all__ = ["MAX_NESTING", "real_array", "real_number", "whole_number"]

#: Deepest list nesting accepted in a numeric field: the library's arrays have at most two
#: dimensions, so anything deeper is malformed (and a deeply nested JSON array would otherwise
#: exhaust the interpreter's recursion limit in numpy).
MAX_NESTING = 8

_NUMBER_TYPES = (int, float, np.integer, np.floating)


def _leaf_problem(x: Any) -> str | None:
    """Why ``x`` is not a number we accept (``None`` when it is one)."""
    if isinstance(x, (bool, np.bool_)):
        return "a boolean is not a number"
    if isinstance(x, (str, bytes)):
        return "a string is not a number"
    if x is None:
        return "null is not a number"
    if not isinstance(x, _NUMBER_TYPES):
        return f"a {type(x).__name__} is not a number"
    if isinstance(x, (int, np.integer)):
        try:
            float(x)
        except OverflowError:
            return "an integer too large for a double"
    return None


def _check_leaves(value: Any, field: str, expected: str) -> None:
    stack = [(value, 0)]
    while stack:
        item, depth = stack.pop()
        if isinstance(item, np.ndarray):
            if item.dtype.kind not in "iuf":
                raise InputError(field, value, f"{expected} (array of dtype {item.dtype})")
            continue
        if isinstance(item, (list, tuple)):
            if depth >= MAX_NESTING:
                raise InputError(field, f"lists nested deeper than {MAX_NESTING}", expected)
            stack.extend((v, depth + 1) for v in item)
            continue
        why = _leaf_problem(item)
        if why is not None:
            raise InputError(field, value, f"{expected} ({why})")


def real_array(value: Any, field: str, expected: str, limit: float | None = None) -> np.ndarray:
    """``value`` (numbers nested in lists/tuples, or a numeric array) as a finite float array.

    ``limit``: largest accepted magnitude (``None``: any finite double). Raises
    :class:`~quasistatic.errors.InputError` naming ``field`` for anything else.
    """
    _check_leaves(value, field, expected)
    try:
        a = np.array(value, dtype=float)
    except (TypeError, ValueError, OverflowError) as err:  # ragged lists, ...
        raise InputError(field, value, expected) from err
    if not np.all(np.isfinite(a)):
        raise InputError(field, value, f"{expected} (finite numbers)")
    if limit is not None and a.size and float(np.max(np.abs(a))) > limit:
        raise InputError(field, value, f"{expected} (magnitudes at most {limit:g})")
    return a


def real_number(value: Any, field: str, expected: str, limit: float | None = None) -> float:
    """``value`` (an int or float, not a bool or string) as a finite float, else InputError."""
    why = _leaf_problem(value)
    if why is not None:
        raise InputError(field, value, f"{expected} ({why})")
    x = float(value)
    if not math.isfinite(x):
        raise InputError(field, value, expected)
    if limit is not None and abs(x) > limit:
        raise InputError(field, value, f"{expected} (magnitude at most {limit:g})")
    return x


def is_integer(value: Any) -> bool:
    """Whether ``value`` is a Python or numpy integer (a bool is not).

    >>> is_integer(3), is_integer(np.int64(3)), is_integer(True), is_integer(3.0)
    (True, True, False, False)
    """
    return isinstance(value, (int, np.integer)) and not isinstance(value, (bool, np.bool_))


def is_real(value: Any) -> bool:
    """Whether ``value`` is a Python or numpy integer or float (a bool is not).

    >>> is_real(0.5), is_real(np.float32(0.5)), is_real(False), is_real("0.5")
    (True, True, False, False)
    """
    return isinstance(value, _NUMBER_TYPES) and not isinstance(value, (bool, np.bool_))


def whole_number(value: Any, field: str, lo: int = 0) -> int:
    """``value`` (a Python or numpy int, not a bool, float or string) at least ``lo``, as an
    int, else InputError.

    >>> whole_number(3, "trials", 1)
    3
    >>> try:
    ...     whole_number(2.5, "trials", 1)
    ... except InputError as err:
    ...     print(err)
    trials: got 2.5, expected a whole number >= 1
    """
    if not is_integer(value) or int(value) < lo:
        raise InputError(field, value, f"a whole number >= {lo}")
    return int(value)
