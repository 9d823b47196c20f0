"""Lazy re-exports for the packages' ``__init__`` files (PEP 562 module ``__getattr__``).

A package names each public object it re-exports and the submodule that defines it; the
submodule is imported the first time the name is looked up (``pkg.X``, ``from pkg import X``,
``from pkg import *``), never by ``import pkg``. Start-up time is part of the library's contract:
a console-script call imports the modules its command uses, not the whole library.

In the package's ``__init__.py``, next to ``if TYPE_CHECKING:`` imports of the same names (for
readers, type checkers and linters)::

    #: submodule -> the names it re-exports
    _LAZY = {"part": ("Edge", "Part"), "grasp": ("Hand", "Contact as GraspContact")}
    __getattr__, __dir__ = lazy_exports(__name__, _LAZY)

A module path is relative to the package (``"part"``, ``"palms.graph"``); ``"X as Y"``
re-exports ``X`` under the name ``Y``, as in an import statement. A resolved name is stored in the
package's namespace, so later look-ups are plain attribute reads.

A re-exported function may share its name with the submodule that defines it (``plan`` in
``quasistatic.palms.plan``): when the import system binds such a submodule onto the package
(it does so whenever the submodule is first imported, from anywhere), the package keeps the
re-exported object instead, exactly as an eager ``from .plan import plan`` would have it.
"""

from __future__ import annotations

import importlib
import sys
import types
from collections.abc import Callable, Mapping, Sequence
from typing import Any

__all__ = ["LazyPackage", "lazy_exports", "flatten"]


def flatten(exports: Mapping[str, Sequence[str]]) -> dict[str, tuple[str, str]]:
    """Public name -> (module, attribute) of a ``module -> names`` map (``"X as Y"``: Y -> X).

    >>> flatten({"grasp": ("Hand", "Contact as GraspContact")})
    {'Hand': ('grasp', 'Hand'), 'GraspContact': ('grasp', 'Contact')}
    """
    out: dict[str, tuple[str, str]] = {}
    for module, names in exports.items():
        for entry in names:
            attribute, _, public = (part.strip() for part in entry.partition(" as "))
            public = public or attribute
            if public in out:
                raise ValueError(f"{public!r} is re-exported twice ({out[public][0]}, {module})")
            out[public] = (module, attribute)
    return out


class LazyPackage(types.ModuleType):
    """The class of a package with lazy re-exports (see :func:`lazy_exports`).

    ``_lazy_exports`` maps each re-exported name to its (module, attribute). Binding a submodule
    onto the package under the name of a re-export of the same name binds the re-exported object
    instead (the import system binds every newly imported submodule onto its package).
    """

    _lazy_exports: dict[str, tuple[str, str]]

    def __setattr__(self, name: str, value: Any) -> None:
        target = self.__dict__.get("_lazy_exports", {}).get(name)
        if (
            target is not None
            and isinstance(value, types.ModuleType)
            and value.__name__ == f"{self.__name__}.{name}"
        ):
            value = _resolve(self.__name__, target)
        super().__setattr__(name, value)


def _resolve(package: str, target: tuple[str, str]) -> Any:
    module, attribute = target
    return getattr(importlib.import_module(f".{module}", package), attribute)


def lazy_exports(
    package: str, exports: Mapping[str, Sequence[str]]
) -> tuple[Callable[[str], Any], Callable[[], list[str]]]:
    """The module ``__getattr__`` and ``__dir__`` of package ``package`` re-exporting ``exports``.

    Arguments:
        package: the package's ``__name__`` (its module must be in ``sys.modules``, as it is
            while its ``__init__`` runs).
        exports: submodule (relative to the package) -> the names it re-exports; ``"X as Y"``
            re-exports the submodule's ``X`` as ``Y``.

    ``__getattr__`` imports the submodule of a listed name on first use and stores the object in
    the package; any other name raises :class:`AttributeError` as for a plain module. ``__dir__``
    lists the package's namespace and every listed name. The package's module becomes a
    :class:`LazyPackage`.
    """
    names = flatten(exports)
    mod = sys.modules[package]
    mod.__class__ = LazyPackage
    mod.__dict__["_lazy_exports"] = names

    def __getattr__(name: str) -> Any:
        target = names.get(name)
        if target is None:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = _resolve(package, target)
        mod.__dict__[name] = value  # later look-ups bypass __getattr__
        return value

    def __dir__() -> list[str]:
        return sorted(set(mod.__dict__) | set(names))

    return __getattr__, __dir__
