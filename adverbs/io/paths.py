"""Output paths checked before the work whose results they will hold.

A command checks every path it will write with :func:`check_output_directory` or
:func:`check_output_file` first, so that a run that cannot save its results fails before it
starts, and nothing is created by the check. The checks live below the command line because the
storage layer refuses paths with the same error.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

from adverbs.errors import AdverbError

__all__ = ["OutputPathError", "check_output_directory", "check_output_file", "describe_os_error"]


class OutputPathError(AdverbError):
    """An output path given on the command line that cannot be written."""


def _probe_folder(path: Path) -> None:
    # Creating a file is the only test that holds for every user (root included) and every
    # file system (read-only ones included); the probe is removed at once.
    fd, probe = tempfile.mkstemp(dir=path, prefix=".adverbs-probe-")
    os.close(fd)
    os.unlink(probe)


def _nearest_existing(path: Path) -> Path:
    path = path.absolute()
    while not path.exists() and path != path.parent:
        path = path.parent
    return path


def _os_reason(error: OSError) -> str:
    return error.strerror or type(error).__name__


def check_output_directory(path: str | os.PathLike[str], option: str) -> Path:
    """``path`` as a folder that can be written into, or :class:`OutputPathError`.

    Nothing is created: a folder that does not exist yet must be creatable under its
    nearest existing ancestor, so a run that fails later leaves no empty folder behind.
    """
    path = Path(path)
    _check_folder(path, path, option)
    return path


def _check_folder(folder: Path, given: Path, option: str) -> None:
    where = folder if folder.exists() else _nearest_existing(folder)
    if not where.is_dir():
        what = "it is not a folder" if where == given.absolute() else f"{where} is not a folder"
        raise OutputPathError(f"{option} {given}: cannot write there: {what}")
    try:
        _probe_folder(where)
    except OSError as error:
        raise OutputPathError(
            f"{option} {given}: cannot write there: {where}: {_os_reason(error)}"
        ) from None


def check_output_file(path: str | os.PathLike[str], option: str) -> Path:
    """``path`` as a file that can be written (created, replaced or appended to), or
    :class:`OutputPathError`. Nothing is created or changed."""
    path = Path(path)
    if path.is_dir():
        raise OutputPathError(f"{option} {path}: cannot write there: it is a folder")
    if path.exists():
        try:
            with open(path, "ab"):
                pass
        except OSError as error:
            raise OutputPathError(
                f"{option} {path}: cannot write there: {_os_reason(error)}"
            ) from None
    _check_folder(path.parent, path, option)
    return path


def describe_os_error(error: OSError, path: str | os.PathLike[str] | None = None) -> str:
    """One line naming the file an ``OSError`` is about (``path`` when it names none)."""
    name = error.filename if error.filename is not None else path
    reason = _os_reason(error)
    if error.filename2 is not None:
        return f"{error.filename} -> {error.filename2}: {reason}"
    return f"{name}: {reason}" if name is not None else f"{reason} ({error})"
