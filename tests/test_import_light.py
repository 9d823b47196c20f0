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
