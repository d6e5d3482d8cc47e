"""Files written whole or not at all.

Every file the toolkit writes (a saved grounding, a label file, results, a picture) goes
through a temporary file in the destination's folder and ``os.replace``, so a reader sees the
old version or the new one, never half of either, and an interrupted write leaves no debris.
"""

from __future__ import annotations

import json
import os
import tempfile
from contextlib import contextmanager
from pathlib import Path
from typing import Any, BinaryIO, Iterator

__all__ = ["replacing", "write_bytes", "write_text", "write_json"]


@contextmanager
def replacing(path: str | os.PathLike[str]) -> Iterator[BinaryIO]:
    """Open a binary stream whose contents replace ``path`` when the block ends cleanly.

    On any exception (Ctrl-C included) the temporary file is removed and ``path`` is left as
    it was.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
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


def write_bytes(path: str | os.PathLike[str], data: bytes) -> None:
    with replacing(path) as handle:
        handle.write(data)


def write_text(path: str | os.PathLike[str], text: str) -> None:
    write_bytes(path, text.encode("utf-8"))


def write_json(path: str | os.PathLike[str], document: Any, indent: int | None = 1,
               ensure_ascii: bool = True) -> None:
    """``document`` as JSON and a final newline; ``indent`` and ``ensure_ascii`` as in
    :func:`json.dumps` (``ensure_ascii=False`` writes non-ASCII text as UTF-8)."""
    write_text(path, json.dumps(document, indent=indent, ensure_ascii=ensure_ascii) + "\n")
