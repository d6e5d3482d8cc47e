"""What every command of ``adverbs`` shares: exit statuses, argument types, output checks.

This module is a leaf: it imports nothing of the package but :mod:`adverbs.errors`, so every
command (the language's own in :mod:`adverbs.commands`, those of :mod:`adverbs.skills` and any
other package's plug-in) imports it without importing the command line itself.

Exit statuses: 0 on success, 1 when a phrase or a run was rejected, 2 on a usage or input error,
130 on Ctrl-C. Every command takes its numeric options through the argument types below, so
``--seed -1`` or ``--jobs 0`` is refused by argparse, naming the option, before any work
starts; output paths are checked with :func:`check_output_directory` and
:func:`check_output_file` before the work whose results they will hold.
"""

from __future__ import annotations

import argparse
import math
import os
import tempfile
from pathlib import Path

from adverbs.errors import AdverbError

EXIT_OK, EXIT_REJECTED, EXIT_USAGE, EXIT_INTERRUPTED = 0, 1, 2, 130
MAX_SEED = 2**32 - 1  # the largest seed scikit-learn's random_state takes


class OutputPathError(AdverbError):
    """An output path given on the command line that cannot be written."""


def _whole_number(text: str) -> int:
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None


def positive_int(text: str) -> int:
    """An argparse type: a whole number of at least 1 (counts, budgets, parallel jobs)."""
    value = _whole_number(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1, got {value}")
    return value


def non_negative_int(text: str) -> int:
    """An argparse type: a whole number of at least 0."""
    value = _whole_number(text)
    if value < 0:
        raise argparse.ArgumentTypeError(f"must not be negative, got {value}")
    return value


def seed(text: str) -> int:
    """An argparse type: a random seed, a whole number from 0 to ``MAX_SEED``."""
    value = _whole_number(text)
    if not 0 <= value <= MAX_SEED:
        raise argparse.ArgumentTypeError(
            f"a seed is a whole number from 0 to {MAX_SEED}, got {value}")
    return value


def non_negative_float(text: str) -> float:
    """An argparse type: a finite number of at least 0 (noise levels)."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not math.isfinite(value) or value < 0:
        raise argparse.ArgumentTypeError(f"must be a finite number of at least 0, got {text}")
    return value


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
            f"{option} {given}: cannot write there: {where}: {_os_reason(error)}") from None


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
                f"{option} {path}: cannot write there: {_os_reason(error)}") from None
    _check_folder(path.parent, path, option)
    return path


def describe_os_error(error: OSError, path: str | os.PathLike[str] | None = None) -> str:
    """One line naming the file an ``OSError`` is about (``path`` when it names none)."""
    name = error.filename if error.filename is not None else path
    reason = _os_reason(error)
    if error.filename2 is not None:
        return f"{error.filename} -> {error.filename2}: {reason}"
    return f"{name}: {reason}" if name is not None else f"{reason} ({error})"
