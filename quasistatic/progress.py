"""Progress bars for long runs: one helper, :func:`progress`, used by every loop that can take
more than a few seconds (sweeps, force-flow grids, benchmarks, robustness studies).

The bar is drawn by `tqdm <https://tqdm.github.io>`_ on **stderr**, so JSON or tables on stdout
stay clean, and only when stderr is a terminal: piped or redirected runs, and the tests, see no
bar at all. Set ``QUASISTATIC_PROGRESS=1`` to force the bar on (``0`` to force it off)::

    from quasistatic.progress import progress

    for x in progress(values, desc="block-finger sweep"):
        ...

When the bar is off, :func:`progress` returns ``iterable`` itself (no overhead, same object).

Example
-------
>>> values = [1, 2, 3]
>>> progress(values, desc="demo", enabled=False) is values
True
"""

from __future__ import annotations

import os
import sys
from collections.abc import Iterable
from typing import TypeVar

__all__ = ["progress", "progress_enabled", "PROGRESS_ENV"]

T = TypeVar("T")

#: Environment variable that forces the bar on ("1") or off ("0") whatever stderr is.
PROGRESS_ENV = "QUASISTATIC_PROGRESS"


def progress_enabled() -> bool:
    """Whether bars are drawn: ``QUASISTATIC_PROGRESS`` if set, else whether stderr is a tty."""
    forced = os.environ.get(PROGRESS_ENV, "").strip()
    if forced in ("0", "1"):
        return forced == "1"
    try:
        return sys.stderr.isatty()
    except (AttributeError, ValueError):  # a replaced or closed stderr
        return False


def progress(iterable: Iterable[T], *, desc: str | None = None, total: int | None = None,
             unit: str = "it", enabled: bool | None = None) -> Iterable[T]:
    """``iterable`` with a progress bar on stderr (see the module docstring for when).

    Parameters
    ----------
    iterable:
        What the loop runs over.
    desc:
        The bar's label, e.g. ``"force flow 41 x 41"``.
    total:
        Number of items when ``len(iterable)`` is not defined.
    unit:
        The name of one item (``"point"``, ``"plan"``).
    enabled:
        ``True``/``False`` to decide here; ``None`` (default): :func:`progress_enabled`.
    """
    if not (progress_enabled() if enabled is None else enabled):
        return iterable
    from tqdm import tqdm

    return tqdm(iterable, desc=desc, total=total, unit=unit, file=sys.stderr, leave=False,
                dynamic_ncols=True)
