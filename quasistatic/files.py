"""Reading input files and writing output files, with one-line errors for every bad path.

Output: :func:`atomic_write` lets a writer fill a temporary file beside the target and then moves
it into place with :func:`os.replace`, so an interrupted or failing writer never leaves a
half-written file behind. It writes only to a new path or over an existing *regular* file: a
directory, a device (``/dev/full``), a FIFO or a symbolic link is never replaced. The CLIs of both
packages and the plotting helpers write through it; :func:`check_output_path` runs the same
checks before a long computation.

Input: :func:`read_json_file` reads a regular file of at most :data:`MAX_INPUT_BYTES`, decodes it
as UTF-8 and parses it as JSON; every failure (no such file, a device such as ``/dev/zero``, a
file too large, a UTF-16 or Latin-1 file, invalid JSON, arrays nested too deeply) is an
:class:`~quasistatic.errors.InputError` that names the file.
"""

from __future__ import annotations

import json
import os
import stat
import tempfile
from collections.abc import Callable
from typing import Any

from .errors import InputError

__all__ = ["MAX_INPUT_BYTES", "atomic_write", "check_output_path", "check_figure_path",
           "figure_format", "read_json_file", "write_json_file", "write_text_file"]

#: Largest input file (part files, system files) read, in bytes: 4 MiB. The largest valid inputs
#: (a part of MAX_VERTICES vertices, a system of MAX_CONTACTS contacts) take well under 1 MiB as
#: JSON; the bound keeps a wrong path (a log, a device) from exhausting memory or time.
MAX_INPUT_BYTES = 4 * 1024 * 1024


def check_output_path(path: Any, field: str = "output file") -> str:
    """Check that ``path`` can be written by :func:`atomic_write`; return it.

    It must be a non-empty string naming a new file in an existing directory, or an existing
    regular file (never a directory, device, FIFO or symbolic link).
    """
    if not isinstance(path, str) or not path.strip():
        raise InputError(field, path, "a non-empty file path")
    if "\0" in path:
        raise InputError(field, path, "a file path without NUL characters")
    try:
        st = os.lstat(path)
    except FileNotFoundError:
        st = None
    except OSError as err:  # ENAMETOOLONG, ENOTDIR, EACCES, ...
        raise InputError(field, path, f"a writable file path ({err.strerror})") from None
    if st is not None and not stat.S_ISREG(st.st_mode):
        kind = ("a directory" if stat.S_ISDIR(st.st_mode) else
                "a symbolic link" if stat.S_ISLNK(st.st_mode) else "a special file")
        raise InputError(field, path, f"a regular file or a new path (it is {kind})")
    directory = os.path.dirname(os.path.abspath(path)) or "."
    if not os.path.isdir(directory):
        raise InputError(field, path, f"a path in an existing directory ({directory!r} does not "
                                      "exist)")
    try:  # a trial file beside the target: a read-only directory or /proc fails here, at once
        fd, trial = tempfile.mkstemp(prefix=".tmp-", dir=directory)
        os.close(fd)
        os.unlink(trial)
    except OSError as err:
        raise InputError(field, path, f"a writable file path ({err.strerror or err})") from None
    return path


def figure_format(path: str) -> str:
    """The image format a figure is saved in: the extension of the file name, lower case
    (``"plot.PDF"`` -> ``"pdf"``), ``"png"`` without one. Only the last path component counts,
    so ``"out.d/figure"`` is a PNG.

    >>> figure_format("runs/fig.SVG"), figure_format("out.d/figure")
    ('svg', 'png')
    """
    return os.path.splitext(os.path.basename(path))[1][1:].lower() or "png"


def check_figure_path(path: Any, field: str = "--plot") -> str:
    """Check, before any work, that a figure can be written to ``path``; return it.

    :func:`check_output_path`, then that matplotlib (the ``[plot]`` extra) is installed and can
    write the format :func:`figure_format` reads from the name (png, pdf, svg, eps, ...).
    Raises :class:`~quasistatic.errors.InputError` naming ``field``, or
    :class:`~quasistatic.extras.MissingExtraError`.
    """
    from .extras import require

    check_output_path(path, field)
    require("matplotlib", "plot", field)
    from matplotlib.backend_bases import FigureCanvasBase

    formats = FigureCanvasBase.get_supported_filetypes()
    fmt = figure_format(path)
    if fmt not in formats:
        raise InputError(field, path, "a file name ending in an image format matplotlib writes ("
                         + ", ".join(f".{f}" for f in sorted(formats)) + "; none: .png)")
    return path


def atomic_write(path: str, write: Callable[[str], None], field: str = "output file") -> None:
    """Call ``write(tmp_path)`` on a temporary file beside ``path``, then move it into place.

    Raises :class:`~quasistatic.errors.InputError` for a path :func:`check_output_path` refuses
    and for any operating-system error while writing (a read-only directory, ``/proc``, a name
    too long, a full disk); the target is then left as it was.
    """
    check_output_path(path, field)
    directory = os.path.dirname(os.path.abspath(path)) or "."
    suffix = os.path.splitext(os.path.basename(path))[1][:16]
    tmp = None
    try:
        fd, tmp = tempfile.mkstemp(prefix=".tmp-", suffix=suffix, dir=directory)
        os.close(fd)
        umask = os.umask(0)
        os.umask(umask)
        write(tmp)
        os.chmod(tmp, 0o666 & ~umask)  # mkstemp makes 0600; give the file the usual mode
        check_output_path(path, field)  # nothing special appeared at the path meanwhile
        os.replace(tmp, path)
    except OSError as err:
        raise InputError(field, path, f"a writable file path ({err.strerror or err})") from None
    finally:
        if tmp is not None and os.path.exists(tmp):
            os.unlink(tmp)


def write_text_file(path: str, text: str, field: str = "output file") -> None:
    """Write ``text`` (UTF-8) through :func:`atomic_write`."""

    def write(tmp: str) -> None:
        with open(tmp, "w", encoding="utf-8") as fh:
            fh.write(text)

    atomic_write(path, write, field)


def write_json_file(path: str, doc: Any, field: str = "output file") -> None:
    """Write ``doc`` as indented JSON (with a final newline) through :func:`atomic_write`."""

    def write(tmp: str) -> None:
        with open(tmp, "w", encoding="utf-8") as fh:
            json.dump(doc, fh, indent=2)
            fh.write("\n")

    atomic_write(path, write, field)


def read_json_file(path: Any, field: str) -> Any:
    """The JSON document in the file ``path`` (UTF-8, at most :data:`MAX_INPUT_BYTES`).

    ``field`` names the input in error messages (e.g. ``"part file"``).
    """
    if not isinstance(path, str) or not path:
        raise InputError(field, path, "a file path")
    try:
        st = os.stat(path)
    except OSError as err:
        raise InputError(field, path, f"an existing file ({err.strerror})") from None
    if not stat.S_ISREG(st.st_mode):
        raise InputError(field, path, "a regular file (not a directory, device or FIFO)")
    if st.st_size > MAX_INPUT_BYTES:
        raise InputError(field, f"{path} ({st.st_size} bytes)",
                         f"a file of at most {MAX_INPUT_BYTES} bytes")
    try:
        with open(path, "rb") as fh:
            data = fh.read(MAX_INPUT_BYTES + 1)
    except OSError as err:
        raise InputError(field, path, f"a readable file ({err.strerror})") from None
    if len(data) > MAX_INPUT_BYTES:
        raise InputError(field, path, f"a file of at most {MAX_INPUT_BYTES} bytes")
    where = f"{field} {path}"
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as err:
        raise InputError(where, f"byte {err.start} (0x{data[err.start]:02x}) is not UTF-8",
                         "a UTF-8 text file (not UTF-16 or Latin-1)") from None
    try:
        return json.loads(text)
    except json.JSONDecodeError as err:
        raise InputError(where, f"invalid JSON at line {err.lineno} column {err.colno}",
                         f"valid JSON ({err.msg})") from None
    except RecursionError:
        raise InputError(where, "JSON nested too deeply", "JSON nested less deeply") from None
