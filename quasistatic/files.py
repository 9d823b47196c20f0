"""Writing output files: every file the library writes is written whole or not at all.

:func:`atomic_write` lets a writer fill a temporary file beside the target and then moves it into
place with :func:`os.replace`, so an interrupted or failing writer never leaves a half-written
file behind. The CLIs of both packages and the plotting helpers write through it.
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Callable

from .errors import InputError

__all__ = ["atomic_write"]


def atomic_write(path: str, write: Callable[[str], None]) -> None:
    """Call ``write(tmp_path)`` on a temporary file beside ``path``, then move it into place.

    Raises :class:`~quasistatic.errors.InputError` when the directory of ``path`` does not exist.
    """
    directory = os.path.dirname(os.path.abspath(path)) or "."
    if not os.path.isdir(directory):
        raise InputError(
            "output file", path, f"a path in an existing directory ({directory!r} does not exist)"
        )
    suffix = os.path.splitext(path)[1]
    fd, tmp = tempfile.mkstemp(prefix=".tmp-", suffix=suffix, dir=directory)
    os.close(fd)
    umask = os.umask(0)
    os.umask(umask)
    try:
        write(tmp)
        os.chmod(tmp, 0o666 & ~umask)  # mkstemp makes 0600; give the file the usual mode
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)
