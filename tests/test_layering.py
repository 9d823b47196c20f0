"""The package layout cannot decay: the import rules between the layers, checked on the source.

Layers, from the bottom up (the two top-level ``__init__.py`` files re-export the public API and
are exempt; so is ``__main__.py``)::

    quasistatic (core)      errors, part, wrench, cone, reuleaux, motions, mu_crit, files
    quasistatic.palms       the two-palm device: imports the core only
    quasistatic.dynamics    beyond quasistatics: imports palms and the core
    quasistatic.cli         the console script: imports anything of quasistatic
    fscells (FS-cells)      imports quasistatic; never fscells.grasp
    fscells.grasp           the enveloping-grasp paper: imports quasistatic; never the FS-cell
                            modules
    fscells.cli             imports anything

quasistatic never imports fscells. Every ``import``/``from`` statement is read with :mod:`ast`,
including those inside functions, and so is every string given to ``importlib.import_module``
and every submodule of a package's lazy re-export map (``_LAZY = {"submodule": (names...)}``,
see :mod:`quasistatic._lazy`): a lazily imported module is an import of the package.
"""

from __future__ import annotations

import ast
import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parent.parent


def layer_of(module: str) -> str:
    """The layer a dotted module name belongs to (``"other"`` outside the two packages)."""
    parts = module.split(".")
    if parts[0] == "quasistatic":
        if len(parts) > 1 and parts[1] in ("palms", "dynamics", "cli"):
            return f"quasistatic.{parts[1]}"
        return "quasistatic.core"
    if parts[0] == "fscells":
        if len(parts) > 1 and parts[1] in ("grasp", "cli"):
            return f"fscells.{parts[1]}"
        return "fscells.fscells"
    return "other"


#: layer -> the layers it may import (besides itself and third-party modules)
ALLOWED = {
    "quasistatic.core": set(),
    "quasistatic.palms": {"quasistatic.core"},
    "quasistatic.dynamics": {"quasistatic.core", "quasistatic.palms"},
    "quasistatic.cli": {"quasistatic.core", "quasistatic.palms", "quasistatic.dynamics"},
    "fscells.fscells": {"quasistatic.core", "quasistatic.palms", "quasistatic.dynamics"},
    "fscells.grasp": {"quasistatic.core"},
    "fscells.cli": {"quasistatic.core", "quasistatic.palms", "quasistatic.dynamics",
                    "quasistatic.cli", "fscells.fscells", "fscells.grasp"},
}
#: files that re-export every layer (the public API) or start the console scripts
EXEMPT_FILES = {"quasistatic/__init__.py", "quasistatic/__main__.py", "fscells/__init__.py",
                "fscells/__main__.py"}


def module_name(path: pathlib.Path, root: pathlib.Path) -> str:
    rel = path.relative_to(root).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


def imported_modules(path: pathlib.Path, root: pathlib.Path) -> list[tuple[int, str]]:
    """(line, absolute dotted name) of everything the file imports."""
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    name = module_name(path, root)
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found: list[tuple[int, str]] = []
    for node in ast.walk(tree):
        if (
            isinstance(node, ast.Assign)
            and any(isinstance(t, ast.Name) and t.id == "_LAZY" for t in node.targets)
            and isinstance(node.value, ast.Dict)
        ):
            found += _lazy_map_imports(node.value, package)
        elif isinstance(node, ast.Import):
            found += [(node.lineno, alias.name) for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[: len(base) - (node.level - 1)]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            found.append((node.lineno, target))
            # ``from . import x`` / ``from .pkg import sub``: the names may be submodules
            found += [(node.lineno, f"{target}.{alias.name}") for alias in node.names]
        elif (
            isinstance(node, ast.Call)
            and isinstance(node.func, ast.Attribute)
            and node.func.attr == "import_module"
            and node.args
            and isinstance(node.args[0], ast.Constant)
            and isinstance(node.args[0].value, str)
        ):
            target = node.args[0].value
            if target.startswith(".") and len(node.args) > 1:
                target = package + target  # import_module(".x", __name__) inside a package
            found.append((node.lineno, target))
    return found


def _relative(package: str, name: str) -> str:
    """The absolute name of the relative module name ``name`` (``".x"``, ``"..x"``) imported
    from ``package``, as ``importlib.import_module(name, package)`` reads it."""
    rest = name.lstrip(".")
    base = package.split(".")
    base = base[: len(base) - (len(name) - len(rest) - 1)]
    return ".".join(base + ([rest] if rest else []))


def _lazy_map_imports(node: ast.Dict, package: str) -> list[tuple[int, str]]:
    """(line, module) of each submodule of a ``_LAZY`` map, and of each name it re-exports
    (a name may be a submodule, as in ``from .pkg import sub``)."""
    found: list[tuple[int, str]] = []
    for key, value in zip(node.keys, node.values, strict=True):
        if not (isinstance(key, ast.Constant) and isinstance(key.value, str)):
            continue
        target = _relative(package, "." + key.value)  # as quasistatic._lazy imports it
        found.append((key.lineno, target))
        names = value.elts if isinstance(value, (ast.Tuple, ast.List)) else []
        found += [(key.lineno, f"{target}.{n.value.split(' as ')[0].strip()}") for n in names
                  if isinstance(n, ast.Constant) and isinstance(n.value, str)]
    return found


def _known(target: str, root: pathlib.Path) -> bool:
    """Whether a dotted name is a module or package of the tree (not a name inside one)."""
    path = root.joinpath(*target.split("."))
    return path.with_suffix(".py").is_file() or (path / "__init__.py").is_file()


def violations(root: pathlib.Path) -> list[str]:
    """Every import that breaks the layering, as ``"file:line: layer imports target"``."""
    out = []
    for package in ("quasistatic", "fscells"):
        for path in sorted((root / package).rglob("*.py")):
            rel = path.relative_to(root).as_posix()
            if rel in EXEMPT_FILES:
                continue
            layer = layer_of(module_name(path, root))
            for line, target in imported_modules(path, root):
                if target.split(".")[0] not in ("quasistatic", "fscells"):
                    continue
                if not _known(target, root):
                    continue  # a name imported from a module, checked through the module
                other = layer_of(target)
                if other == layer or other in ALLOWED[layer]:
                    continue
                out.append(f"{rel}:{line}: {layer} imports {target} ({other})")
    return out


def test_the_source_tree_keeps_its_layers():
    assert violations(ROOT) == []


def test_every_module_of_the_tree_is_in_a_known_layer():
    modules = [module_name(p, ROOT) for pkg in ("quasistatic", "fscells")
               for p in (ROOT / pkg).rglob("*.py")]
    assert len(modules) > 40  # the scan sees the tree
    assert all(layer_of(m) in ALLOWED for m in modules)


def test_the_lazy_re_export_maps_are_read():
    """The ``_LAZY`` map of a package ``__init__`` counts as its imports (its ``if
    TYPE_CHECKING:`` imports are read too, but the map is what runs)."""
    path = ROOT / "quasistatic" / "palms" / "__init__.py"
    tree = ast.parse(path.read_text(encoding="utf-8"))
    lines = {n.lineno for n in ast.walk(tree) if isinstance(n, ast.Assign)
             and any(isinstance(t, ast.Name) and t.id == "_LAZY" for t in n.targets)}
    assert len(lines) == 1
    (start,) = lines
    in_map = {target for line, target in imported_modules(path, ROOT) if line > start}
    assert {"quasistatic.palms.homing", "quasistatic.palms.graph"} <= in_map


def _tree(tmp_path: pathlib.Path, files: dict[str, str]) -> pathlib.Path:
    for rel, text in files.items():
        path = tmp_path / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    return tmp_path


@pytest.mark.parametrize(
    ("rel", "text", "expected"),
    [
        ("quasistatic/part.py", "from .palms.energy import x\n", "quasistatic.palms.energy"),
        ("quasistatic/part.py", "def f():\n    import quasistatic.dynamics.impact\n",
         "quasistatic.dynamics.impact"),
        ("quasistatic/palms/energy.py", "from ..dynamics import impact\n",
         "quasistatic.dynamics.impact"),
        ("quasistatic/cone.py", "import fscells.system\n", "fscells.system"),
        ("quasistatic/palms/energy.py", "from ..cli.framework import atomic_write\n",
         "quasistatic.cli.framework"),
        ("fscells/grasp/sliding.py", "from ..jamming import jamming_lp\n", "fscells.jamming"),
        ("fscells/system.py", "from .grasp.grasp import Hand\n", "fscells.grasp.grasp"),
        ("fscells/system.py", "import importlib\nimportlib.import_module('fscells.grasp.grasp')\n",
         "fscells.grasp.grasp"),
        ("quasistatic/palms/__init__.py", "_LAZY = {'.dynamics.impact': ('impact_angle',)}\n",
         "quasistatic.dynamics.impact"),
        ("fscells/grasp/__init__.py", "_LAZY = {'.jamming': ('jamming_lp',)}\n",
         "fscells.jamming"),
        ("fscells/grasp/__init__.py", "_LAZY = {'.': ('system',)}\n", "fscells.system"),
    ],
)
def test_a_deliberate_violation_is_caught(tmp_path, rel, text, expected):
    skeleton = {
        "quasistatic/__init__.py": "", "quasistatic/part.py": "", "quasistatic/cone.py": "",
        "quasistatic/palms/__init__.py": "", "quasistatic/palms/energy.py": "",
        "quasistatic/dynamics/__init__.py": "", "quasistatic/dynamics/impact.py": "",
        "quasistatic/cli/__init__.py": "", "quasistatic/cli/framework.py": "",
        "fscells/__init__.py": "", "fscells/system.py": "", "fscells/jamming.py": "",
        "fscells/grasp/__init__.py": "", "fscells/grasp/grasp.py": "",
        "fscells/grasp/sliding.py": "",
    }
    root = _tree(tmp_path, skeleton)
    assert violations(root) == []  # the skeleton alone is clean
    _tree(tmp_path, {rel: text})
    found = violations(root)
    assert found, "the violation was not caught"
    assert all(rel in line for line in found), found
    assert any(expected in line for line in found), found


def test_allowed_imports_are_not_flagged(tmp_path):
    root = _tree(tmp_path, {
        "quasistatic/__init__.py": "from .palms import energy\n",
        "quasistatic/part.py": "from .errors import InputError\n", "quasistatic/errors.py": "",
        "quasistatic/palms/__init__.py": "",
        "quasistatic/palms/energy.py": "from ..part import P\n",
        "quasistatic/dynamics/__init__.py": "",
        "quasistatic/dynamics/impact.py": "from ..palms.energy import U\nfrom ..part import P\n",
        "fscells/__init__.py": "", "fscells/system.py": "from quasistatic.part import P\n",
        "fscells/grasp/__init__.py": "",
        "fscells/grasp/grasp.py": "from quasistatic.part import P\n",
    })
    assert violations(root) == []
