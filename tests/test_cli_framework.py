"""The shared CLI machinery: one-line errors with status 2, atomic writes, JSON-safe output."""

import math
import os
import stat

import numpy as np
import pytest

from quasistatic.cli import main as quasistatic_main
from quasistatic.cli.framework import to_jsonable
from quasistatic.errors import InputError
from quasistatic.files import atomic_write


def test_atomic_write_leaves_nothing_when_the_writer_fails(tmp_path):
    target = tmp_path / "out.json"

    def broken(path):
        with open(path, "w") as fh:
            fh.write("half")
        raise RuntimeError("boom")

    with pytest.raises(RuntimeError):
        atomic_write(str(target), broken)
    assert not target.exists()
    assert os.listdir(tmp_path) == []


def test_atomic_write_mode_follows_umask(tmp_path):
    target = tmp_path / "out.txt"
    atomic_write(str(target), lambda p: open(p, "w").write("ok"))
    umask = os.umask(0)
    os.umask(umask)
    assert target.read_text() == "ok"
    assert stat.S_IMODE(os.stat(target).st_mode) == 0o666 & ~umask


def test_atomic_write_missing_directory_is_an_input_error(tmp_path):
    with pytest.raises(InputError, match="does not exist"):
        atomic_write(str(tmp_path / "no" / "such.txt"), lambda p: None)


def test_to_jsonable_maps_numpy_and_non_finite_values():
    raw = {"a": np.float64(1.5), "b": np.array([1, 2]), "c": math.inf, "d": np.bool_(1)}
    doc = to_jsonable(raw)
    assert doc == {"a": 1.5, "b": [1, 2], "c": None, "d": True}


@pytest.mark.parametrize(
    "argv",
    [[], ["no-such-command"], ["mu-crit"], ["mu-crit", "square", "--mu"]],
)
def test_usage_errors_are_one_line_with_status_2(argv, capsys):
    assert quasistatic_main(argv) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    assert len(captured.err.strip().splitlines()) == 1
    assert "Traceback" not in captured.err
