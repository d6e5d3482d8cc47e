"""Files written whole or not at all.

Every file the toolkit writes whole (a saved grounding, results, a picture) goes through a
temporary file in the destination's folder and ``os.replace``, so a reader sees the old version
or the new one, never half of either, and an interrupted write leaves no debris.

The new file gets the permissions of the file it replaces, or, for a new file, those the umask
gives any file a program creates (``0o666`` less the umask), as a file written in place would.
"""

from __future__ import annotations

import json
import os
import secrets
import stat
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any, BinaryIO

__all__ = ["replacing", "write_bytes", "write_text", "write_json"]


@contextmanager
def replacing(path: str | os.PathLike[str]) -> Iterator[BinaryIO]:
    """Open a binary stream whose contents replace ``path`` when the block ends cleanly.

    On any exception (Ctrl-C included) the temporary file is removed and ``path`` is left as
    it was.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = _temporary(path)
    try:
        with os.fdopen(fd, "wb") as handle:
            yield handle
            handle.flush()
            os.fsync(handle.fileno())
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise


def _temporary(path: Path) -> tuple[int, str]:
    """A new file beside ``path``, with the permissions ``path`` has (or the umask gives)."""
    try:
        mode = stat.S_IMODE(os.stat(path).st_mode)
    except FileNotFoundError:
        mode = None
    while True:
        tmp = str(path.parent / f".{path.name}.{secrets.token_hex(4)}.tmp")
        try:
            # os.open applies the umask to 0o666, as any program creating a file does;
            # tempfile.mkstemp would give 0o600 whatever the umask.
            fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)
        except FileExistsError:
            continue
        if mode is not None:
            try:
                os.fchmod(fd, mode)
            except OSError:  # a file system without permissions (FAT) keeps its own
                pass
        return fd, tmp


def write_bytes(path: str | os.PathLike[str], data: bytes) -> None:
    with replacing(path) as handle:
        handle.write(data)


def write_text(path: str | os.PathLike[str], text: str) -> None:
    write_bytes(path, text.encode("utf-8"))


def write_json(
    path: str | os.PathLike[str], document: Any, indent: int | None = 1, ensure_ascii: bool = True
) -> None:
    """``document`` as JSON and a final newline; ``indent`` and ``ensure_ascii`` as in
    :func:`json.dumps` (``ensure_ascii=False`` writes non-ASCII text as UTF-8)."""
    write_text(path, json.dumps(document, indent=indent, ensure_ascii=ensure_ascii) + "\n")
