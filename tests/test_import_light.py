"""Start-up is a contract: importing the packages (and their CLIs) pulls in no heavy module.

scipy.optimize, scipy.sparse, sympy, cvxpy and matplotlib are imported inside the functions that
use them. Each check runs a fresh interpreter and reads its ``sys.modules`` (no timing).
"""

from __future__ import annotations

import json
import subprocess
import sys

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
