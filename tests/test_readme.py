"""Every command and snippet in README.md and docs/*.md runs and shows what the page says.

How README commands and their output are checked (follow it for anything you add)
----------------------------------------------------------------------------------
The pages are read in order (README.md, then docs/*.md by name); each fenced block is one test.

* ```` ```console ```` blocks are shell sessions. A line starting with ``$ `` is a command; the
  lines after it, up to the next ``$ `` line or the end of the block, are its expected output
  (stdout followed by stderr). Commands must use the forms that work after the README's two
  set-up commands:

  - ``$ .venv/bin/quasistatic ARGS`` and ``$ .venv/bin/fscells ARGS`` run in-process through
    :func:`quasistatic.cli.main` / :func:`fscells.cli.main` (fast: no interpreter start-up);
  - ``$ .venv/bin/python examples/NAME.py ARGS`` runs the script as a subprocess of the current
    interpreter (slow: show only quick runs, such as ``--quick``; long runs go in a ``bash``
    block, see below);
  - ``$ echo $?`` prints the previous command's exit status. Any other command must exit 0, so a
    command that fails on purpose is followed by ``$ echo $?`` and its status (``2``).

  A shell comment after a command (``  # ...``) is ignored; the command line is split like a
  POSIX shell would (:func:`shlex.split`), so quote arguments with spaces.
* Output is compared after stripping trailing whitespace of each line, with doctest's ELLIPSIS
  rule: ``...`` matches any text, within a line or across lines. Use it for what varies between
  runs or machines (timings, long JSON): ``{"part": "rectangle-3x2", ...}`` or a line ``...``
  standing for several lines. A command whose expected output is empty must print nothing.
* All blocks of a page run in page order in one temporary directory per page, with ``examples``
  (and ``notes``) linked into it as in a clone, so a file written by one command
  (``--export bf.json``) can be read in a later block, and ``examples/parts/*.json`` are found.
* ```` ```python ```` blocks run in page order in one namespace per page (later blocks may use
  names of earlier ones), in the same directory; they must not raise. ```` ```pycon ```` blocks
  (``>>>`` prompts) are doctests (ELLIPSIS and NORMALIZE_WHITESPACE), in the same namespace.
* ```` ```py ```` blocks are shown, not run: only for Python that takes more than a few seconds
  (symbolic derivations), whose functions other tests cover.
* ```` ```bash ```` blocks are shown, not run: the set-up commands (the first ``bash`` block of
  README.md, whose second line ``.ci/run`` must contain verbatim) and long runs such as full
  benchmarks. Every ``examples/*.py`` script is still run with ``--quick`` by ``.ci/run``.
  Other languages (``json``, ``text``) are not run.
"""

from __future__ import annotations

import contextlib
import doctest
import io
import os
import re
import shlex
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
#: Directories of the clone linked into each page's working directory.
LINKED = ("examples", "notes")
#: Seconds an example script shown in a console block may take (a quick run, not a benchmark).
SCRIPT_TIMEOUT_S = 120

_FENCE = re.compile(r"^```(\w*)[^\n]*\n(.*?)^```\s*$", re.M | re.S)


@dataclass(frozen=True)
class Block:
    page: Path
    line: int
    lang: str
    text: str

    @property
    def id(self) -> str:
        return f"{self.page.name}:{self.line}:{self.lang}"


def blocks(page: Path) -> list[Block]:
    text = page.read_text(encoding="utf-8")
    found = []
    for m in _FENCE.finditer(text):
        line = text.count("\n", 0, m.start()) + 1
        found.append(Block(page, line, m.group(1), m.group(2)))
    return found


ALL = [b for page in PAGES for b in blocks(page)]
RUN = [b for b in ALL if b.lang in ("console", "python", "pycon")]


# ---------------------------------------------------------------------- sessions
def parse_session(text: str) -> list[tuple[str, str]]:
    """``[(command, expected output), ...]`` of a console block."""
    steps: list[tuple[str, list[str]]] = []
    for line in text.splitlines():
        if line.startswith("$ "):
            steps.append((line[2:], []))
        elif steps:
            steps[-1][1].append(line)
        elif line.strip():
            raise AssertionError(f"console block: output before the first '$ ' line: {line!r}")
    return [(cmd, "\n".join(out)) for cmd, out in steps]


def run_command(argv: list[str]) -> tuple[int, str]:
    """Run one README command; return (exit status, stdout + stderr)."""
    prog = argv[0]
    if prog in (".venv/bin/quasistatic", ".venv/bin/fscells"):
        if prog.endswith("quasistatic"):
            from quasistatic.cli import main
        else:
            from fscells.cli import main
        out, err = io.StringIO(), io.StringIO()
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            try:
                status = main(argv[1:])
            except SystemExit as exc:  # --help / --version
                status = exc.code if isinstance(exc.code, int) else 0
        return status, out.getvalue() + err.getvalue()
    if prog == ".venv/bin/python" and len(argv) > 1 and argv[1].startswith("examples/"):
        env = {**os.environ, "MPLBACKEND": "Agg"}
        p = subprocess.run([sys.executable, *argv[1:]], capture_output=True, text=True,
                           timeout=SCRIPT_TIMEOUT_S, env=env)
        return p.returncode, p.stdout + p.stderr
    raise AssertionError(f"unsupported README command {' '.join(argv)!r}: use "
                         ".venv/bin/quasistatic, .venv/bin/fscells or "
                         ".venv/bin/python examples/NAME.py")


def same_output(expected: str, got: str) -> bool:
    exp = "\n".join(line.rstrip() for line in expected.strip("\n").splitlines())
    out = "\n".join(line.rstrip() for line in got.strip("\n").splitlines())
    checker = doctest.OutputChecker()
    return checker.check_output(exp + "\n", out + "\n", doctest.ELLIPSIS)


@pytest.fixture(scope="module")
def workdirs(tmp_path_factory):
    """One working directory per page (examples/ and notes/ linked in) and one namespace."""
    made: dict[Path, tuple[Path, dict]] = {}

    def get(page: Path) -> tuple[Path, dict]:
        if page not in made:
            d = tmp_path_factory.mktemp(page.stem)
            for name in LINKED:
                if (ROOT / name).exists():
                    (d / name).symlink_to(ROOT / name, target_is_directory=True)
            made[page] = (d, {"__name__": f"readme_{page.stem}"})
        return made[page]

    return get


@pytest.mark.parametrize("block", RUN, ids=[b.id for b in RUN])
def test_block(block: Block, workdirs, monkeypatch):
    cwd, namespace = workdirs(block.page)
    monkeypatch.chdir(cwd)
    monkeypatch.setenv("MPLBACKEND", "Agg")
    if block.lang == "console":
        status = 0
        for cmd, expected in parse_session(block.text):
            argv = shlex.split(cmd, comments=True)
            if argv == ["echo", "$?"]:
                got, status = str(status), 0
            else:
                assert status == 0, f"{block.id}: the previous command exited {status}"
                status, got = run_command(argv)
            assert same_output(expected, got), (
                f"{block.id}: `{cmd}` printed\n{got}\n--- the page shows ---\n{expected}")
        assert status == 0, f"{block.id}: the last command exited {status}"
    elif block.lang == "python":
        exec(compile(block.text, f"{block.id}", "exec"), namespace)
    else:
        test = doctest.DocTestParser().get_doctest(block.text, namespace, block.id,
                                                   str(block.page), block.line)
        runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
        out = io.StringIO()
        runner.run(test, out=out.write, clear_globs=False)
        assert runner.failures == 0, out.getvalue()


# ---------------------------------------------------------------------- page-wide rules
def test_setup_commands_are_the_ci_ones():
    """The README's first bash block is the two set-up commands; .ci/run runs the second."""
    setup = next(b for b in blocks(ROOT / "README.md") if b.lang == "bash")
    lines = [line for line in setup.text.splitlines() if line.strip()]
    assert len(lines) == 2, lines
    assert lines[0].startswith("python3 -m venv .venv && .venv/bin/pip install .")
    assert lines[1] in (ROOT / ".ci" / "run").read_text(encoding="utf-8").splitlines()


def test_commands_use_the_venv_form():
    """No bare ``quasistatic ...``/``fscells ...``/``python ...`` command in any shown block."""
    bare = re.compile(r"^(\$ )?(quasistatic|fscells|python|pip|PYTHONPATH=\S*)\s")
    for b in ALL:
        if b.lang not in ("console", "bash"):
            continue
        for line in b.text.splitlines():
            assert not bare.match(line), f"{b.id}: {line!r} (use the .venv/bin/... form)"


def test_every_example_script_is_documented():
    """Each examples/*.py appears in README.md with its exact run command."""
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    for script in sorted((ROOT / "examples").glob("*.py")):
        if script.name.startswith("_"):
            continue
        assert f".venv/bin/python examples/{script.name}" in readme, script.name


def test_no_work_item_comments():
    """The pages speak to users: no HTML comments about sections or work items."""
    for page in PAGES:
        assert "<!--" not in page.read_text(encoding="utf-8"), page.name


def test_session_parser():
    steps = parse_session("$ a  # c\nout 1\nout 2\n$ echo $?\n0\n")
    assert steps == [("a  # c", "out 1\nout 2"), ("echo $?", "0")]
    assert same_output("took ... s\n...\nend", "took 1.5 s\nx\ny\nend  ")
    assert not same_output("a\nb", "a\nc")
