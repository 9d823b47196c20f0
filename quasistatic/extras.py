"""Optional dependencies ("extras"): import them through :func:`require`.

Some features need a package that ``pip install .`` does not install: plots need matplotlib (the
``[plot]`` extra), simulations mujoco (``[sim]``), distributed studies dask (``[dask]``). Every
optional import in the library goes through :func:`require`, so a missing package is one clear
error naming the extra to install, never a ``ModuleNotFoundError`` traceback::

    from quasistatic.extras import require

    def plot_something(path):
        require("matplotlib", "plot")          # raises MissingExtraError if absent
        from matplotlib.figure import Figure   # the real import, inside the function
        ...

The CLIs turn :class:`MissingExtraError` (a :class:`~quasistatic.errors.QuasistaticError`) into
one stderr line such as ``quasistatic: error: --plot needs matplotlib, which is not installed:
pip install '.[plot]'`` and exit status 2.

Example
-------
>>> require("math", "plot").pi > 3
True
>>> require("no_such_module_xyz", "plot")
Traceback (most recent call last):
...
quasistatic.extras.MissingExtraError: no_such_module_xyz is not installed: pip install '.[plot]'
"""

from __future__ import annotations

import importlib
from types import ModuleType

from .errors import QuasistaticError

__all__ = ["MissingExtraError", "require", "EXTRAS"]

#: The extras of ``pyproject.toml`` and the packages each one provides.
EXTRAS = {
    "plot": ("matplotlib",),
    "sim": ("mujoco",),
    "dask": ("dask", "distributed"),
}


class MissingExtraError(QuasistaticError):
    """An optional package is not installed; the message names the extra that provides it.

    Attributes
    ----------
    module:
        The missing top-level package (``"matplotlib"``).
    extra:
        The extra that installs it (``"plot"``): ``pip install '.[plot]'``.
    """

    def __init__(self, module: str, extra: str, feature: str | None = None) -> None:
        self.module = module
        self.extra = extra
        self.feature = feature
        what = f"{feature} needs {module}, which is not installed" if feature else (
            f"{module} is not installed")
        super().__init__(f"{what}: pip install '.[{extra}]'")


def require(module: str, extra: str, feature: str | None = None) -> ModuleType:
    """Import and return ``module``, or raise :class:`MissingExtraError` naming ``extra``.

    Parameters
    ----------
    module:
        Module to import, e.g. ``"matplotlib"`` or ``"matplotlib.figure"``.
    extra:
        The ``pyproject.toml`` extra that installs it (``"plot"``, ``"sim"``, ``"dask"``).
    feature:
        What needs it, for the message (``"--plot"``); optional.
    """
    try:
        return importlib.import_module(module)
    except ImportError as err:
        top = module.split(".")[0]
        missing = getattr(err, "name", None)
        if missing is not None and missing.split(".")[0] != top:
            raise  # the package is there but one of its own dependencies is broken
        raise MissingExtraError(top, extra, feature) from err
