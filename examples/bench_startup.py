"""Start-up time of the console scripts against the interpreter and ``import numpy``.

Run:  .venv/bin/python examples/bench_startup.py [--repeat 9] [--quick]

Each command runs in a fresh interpreter ``--repeat`` times; the table gives the minimum (the
figure least inflated by other load on the machine) and the median wall time, and the ratio of
the minimum to that of ``import numpy`` (the floor of any command that computes: each needs numpy).
Targets: ``quasistatic --help`` under 0.5 s, ``quasistatic mu-crit rectangle-3x2`` under 0.8 s.
The load average is printed with the figures. ``--quick`` runs each command once, without the
warm-up run (CI: checks that every command starts).
The commands run with byte-code caching on (``PYTHONDONTWRITEBYTECODE`` removed from their
environment) after one warm-up run each, as an installed library runs: without cached byte code
every start compiles the sources again (about 0.15 s more).
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import time

COMMANDS = {
    "python -c pass": ["-c", "pass"],
    "import numpy": ["-c", "import numpy"],
    "import quasistatic": ["-c", "import quasistatic"],
    "import fscells": ["-c", "import fscells"],
    "quasistatic --help": ["-m", "quasistatic", "--help"],
    "quasistatic mu-crit rectangle-3x2": ["-m", "quasistatic", "mu-crit", "rectangle-3x2"],
    "quasistatic graph rectangle-3x2 --json": ["-m", "quasistatic", "graph", "rectangle-3x2",
                                               "--json"],
    "fscells --help": ["-m", "fscells", "--help"],
    "fscells graph rectangle-3x2 --mu 0.5 --json": ["-m", "fscells", "graph", "rectangle-3x2",
                                                    "--mu", "0.5", "--json"],
}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=9, help="runs per command (default 9)")
    ap.add_argument("--quick", action="store_true", help="one run per command, no warm-up")
    args = ap.parse_args()
    repeat = 1 if args.quick else max(1, args.repeat)
    print(f"load average {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores; {repeat} runs each")
    print(f"{'command':<46}{'min s':>8}{'median s':>10}{'min / numpy':>13}")
    numpy_min = None
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    for name, argv in COMMANDS.items():
        if not args.quick:  # the warm-up run writes the byte-code cache
            subprocess.run([sys.executable, *argv], stdout=subprocess.DEVNULL, check=True,
                           env=env)
        times = []
        for _ in range(repeat):
            t0 = time.perf_counter()
            subprocess.run([sys.executable, *argv], stdout=subprocess.DEVNULL, check=True,
                           env=env)
            times.append(time.perf_counter() - t0)
        best = min(times)
        if name == "import numpy":
            numpy_min = best
        ratio = f"{best / numpy_min:.2f}" if numpy_min else "-"
        print(f"{name:<46}{best:>8.3f}{statistics.median(times):>10.3f}{ratio:>13}")


if __name__ == "__main__":
    main()
