"""Start-up is a contract: importing the packages (and their CLIs) pulls in no heavy module.

scipy.optimize, scipy.sparse, sympy, cvxpy and matplotlib are imported inside the functions that
use them. Each check runs a fresh interpreter and reads its ``sys.modules`` (no timing).
"""

from __future__ import annotations

import json
import subprocess
import sys
from collections.abc import Sequence

import pytest

HEAVY = ("scipy.optimize", "scipy.sparse", "scipy.linalg", "sympy", "cvxpy", "matplotlib")


def _loaded_after(code: str) -> set[str]:
    probe = f"{code}\nimport json, sys\nprint(json.dumps(sorted(sys.modules)))"
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True,
                         check=True)
    return set(json.loads(out.stdout.splitlines()[-1]))


@pytest.mark.parametrize("code", [
    "import quasistatic, quasistatic.cli",
    "import fscells, fscells.cli",
])
def test_import_pulls_in_no_heavy_module(code):
    loaded = _loaded_after(code)
    heavy = sorted(m for m in loaded if m in HEAVY or m.startswith(tuple(h + "." for h in HEAVY)))
    assert heavy == []


def test_mu_crit_table_needs_no_sympy():
    """The mu_crit table is served by the generated lambdified module, not a derivation."""
    loaded = _loaded_after(
        "from quasistatic import builtin_part, mu_crit_table\n"
        "mu_crit_table(builtin_part('rectangle-3x2'), mus=('0.2',))"
    )
    assert "sympy" not in loaded


def test_fscells_squeeze_plan_graph_home_need_no_sympy():
    """mu_jam and the squeeze classification are served by the generated module
    ``fscells/device/_mu_jam_lambdified.py``: no derivation at run time."""
    loaded = _loaded_after(
        "import contextlib, io\n"
        "from fscells.cli import main\n"
        "with contextlib.redirect_stdout(io.StringIO()):\n"
        "    assert main(['squeeze', 'rectangle-3x2', '--edge', '0', '--palm', 'right',\n"
        "                 '--opening', '1.2', '--mu', '0.5']) == 0\n"
        "    assert main(['plan', 'rectangle-3x2', '--start', '0:left', '--goal', '3:any',\n"
        "                 '--mu', '0.3']) == 0\n"
        "    assert main(['graph', 'rectangle-3x2', '--mu', '0.5']) == 0\n"
        "    assert main(['home', 'rectangle-3x2', '--mu', '0.5']) == 0\n"
    )
    assert "sympy" not in loaded


#: the modules of the two packages that ``import quasistatic`` / ``import fscells`` load: the
#: exception types and the lazy re-export machinery; every other name is imported on first use
EAGER_MODULES = {"quasistatic", "quasistatic._lazy", "quasistatic.errors", "quasistatic.extras",
                 "fscells"}
#: what importing a package must not load (numpy itself included: nothing eager needs it)
NOT_AT_IMPORT = ("numpy", "networkx", "scipy", "quasistatic.cone", "quasistatic.palms",
                 "quasistatic.palms.homing", "quasistatic.dynamics", "fscells.device",
                 "fscells.grasp")


def _ours(loaded: set[str]) -> set[str]:
    return {m for m in loaded if m.split(".")[0] in ("quasistatic", "fscells")}


def _under(loaded: set[str], roots: Sequence[str]) -> list[str]:
    """The modules of ``loaded`` that are one of ``roots`` or inside one."""
    return sorted(m for m in loaded if m in roots or m.startswith(tuple(r + "." for r in roots)))


@pytest.mark.parametrize("code", ["import quasistatic", "import fscells",
                                  "import quasistatic, fscells"])
def test_importing_a_package_loads_only_its_errors(code):
    loaded = _loaded_after(code)
    assert _ours(loaded) <= EAGER_MODULES
    assert _under(loaded, NOT_AT_IMPORT) == []


def _cli_loads(package: str, argv: list[str]) -> set[str]:
    return _loaded_after(
        "import contextlib, io\n"
        f"from {package}.cli import main\n"
        "with contextlib.redirect_stdout(io.StringIO()):\n"
        f"    assert main({argv!r}) == 0\n"
    )


def test_fscells_graph_loads_only_what_it_runs():
    """The squeeze graph needs the two-palm device and the FS-cell analysis: not the grasps,
    the dynamics, an LP solver, networkx (the graph's components are its own) or the other
    commands."""
    loaded = _cli_loads("fscells", ["graph", "rectangle-3x2", "--mu", "0.5"])
    assert "fscells.device.annotate" in loaded  # the probe saw the command run
    assert _under(loaded, ("fscells.grasp", "quasistatic.dynamics", "cvxpy", "scipy.optimize",
                           "sympy", "matplotlib", "networkx")) == []
    assert {m for m in loaded if m.startswith("fscells.cli.")} == {"fscells.cli.graph"}


def test_quasistatic_graph_loads_only_what_it_runs():
    loaded = _cli_loads("quasistatic", ["graph", "rectangle-3x2", "--json"])
    assert "quasistatic.palms.graph" in loaded
    assert _under(loaded, ("fscells", "quasistatic.dynamics", "quasistatic.palms.homing",
                           "quasistatic.cone", "scipy", "cvxpy", "sympy", "matplotlib",
                           "networkx")) == []
    assert {m for m in loaded if m.startswith("quasistatic.cli.")} == {
        "quasistatic.cli.framework", "quasistatic.cli.graph"}


def test_help_and_a_bad_command_still_load_every_command():
    """Without a known command the parser is the full one (help and errors list them all)."""
    code = ("import contextlib, io\n"
            "from quasistatic.cli import COMMAND_MODULES, main\n"
            "with contextlib.redirect_stderr(io.StringIO()):\n"
            "    assert main(['no-such-command']) == 2\n")
    loaded = _loaded_after(code)
    from quasistatic.cli import COMMAND_MODULES

    assert {f"quasistatic.cli.{m}" for m in COMMAND_MODULES} <= loaded


#: every package whose ``__init__`` re-exports its submodules' names lazily
LAZY_PACKAGES = ("quasistatic", "quasistatic.palms", "quasistatic.dynamics", "fscells",
                 "fscells.device", "fscells.grasp")


def test_every_exported_name_resolves_and_the_lazy_map_covers_all():
    """In a fresh interpreter, per package: the names bound by ``import pkg`` (the eager ones,
    errors only) and the lazy map together are exactly ``__all__``; each name resolves through
    ``pkg.X`` to the object of the module the map names, ``from pkg import *`` binds them all,
    and ``dir(pkg)`` lists them."""
    code = f"""
import importlib, json
packages = [importlib.import_module(name) for name in {LAZY_PACKAGES!r}]
eagers = [sorted(n for n in pkg.__all__ if n in vars(pkg)) for pkg in packages]  # none resolved
report = {{}}
for pkg, eager in zip(packages, eagers):
    name, lazy = pkg.__name__, pkg._lazy_exports
    wrong = [n for n, (mod, attr) in lazy.items()
             if getattr(pkg, n) is not getattr(importlib.import_module("." + mod, name), attr)]
    star = {{}}
    exec(f"from {{name}} import *", star)
    report[name] = dict(all=sorted(pkg.__all__), n_all=len(pkg.__all__), eager=eager,
                        lazy=sorted(lazy), wrong=wrong,
                        unbound=sorted(set(pkg.__all__) - set(star)),
                        undir=sorted(set(pkg.__all__) - set(dir(pkg))))
print(json.dumps(report))
"""
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    report = json.loads(out.stdout.splitlines()[-1])
    errors = {"InputError", "QuasistaticError", "SolverError", "MissingExtraError", "require"}
    for name, r in report.items():
        assert r["n_all"] == len(r["all"]), f"{name}.__all__ lists a name twice"
        assert set(r["eager"]) <= errors, name
        assert sorted(r["lazy"] + r["eager"]) == r["all"], name
        assert r["wrong"] == [] and r["unbound"] == [] and r["undir"] == [], (name, r)


@pytest.mark.parametrize("name", LAZY_PACKAGES)
def test_the_type_checking_imports_are_the_lazy_map(name):
    """Readers, type checkers and linters see the ``if TYPE_CHECKING:`` imports; the package
    runs its lazy map: both name the same objects (so the layering check of either holds)."""
    import ast
    import importlib
    import pathlib

    pkg = importlib.import_module(name)
    tree = ast.parse(pathlib.Path(pkg.__file__).read_text(encoding="utf-8"))
    seen = {}
    for node in tree.body:
        if isinstance(node, ast.If) and ast.unparse(node.test) == "TYPE_CHECKING":
            for imp in node.body:
                assert isinstance(imp, ast.ImportFrom) and imp.level >= 1
                module = "." * (imp.level - 1) + (imp.module or "")
                seen.update({a.asname or a.name: (module, a.name) for a in imp.names})
    assert seen == pkg._lazy_exports


#: re-exported functions that share their name with the submodule defining them
SAME_NAME_AS_MODULE = ("quasistatic.palms.plan", "quasistatic.mu_crit", "fscells.device.squeeze",
                       "fscells.device.mu_jam", "quasistatic.dynamics.rotating_palm")


@pytest.mark.parametrize("dotted", SAME_NAME_AS_MODULE)
def test_a_function_named_like_its_module_stays_the_function(dotted):
    """Importing the submodule first (the import system binds it onto the package) leaves the
    package's name bound to the function, as an eager ``from .plan import plan`` did."""
    package, _, name = dotted.rpartition(".")
    code = (f"import importlib, inspect, {package}\n"
            f"sub = importlib.import_module({dotted!r})\n"
            f"from {package} import {name} as f\n"
            f"assert inspect.isfunction(f) and f is sub.{name}, f\n"
            f"assert {package}.{name} is f\n")
    subprocess.run([sys.executable, "-c", code], check=True)


def test_a_name_exported_twice_is_refused():
    from quasistatic._lazy import flatten

    with pytest.raises(ValueError, match="'Hand' is re-exported twice"):
        flatten({"grasp": ("Hand",), "sliding": ("Contact as Hand",)})
