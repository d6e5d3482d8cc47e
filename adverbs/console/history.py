"""The line history a person's prompts keep between sessions.

``adverbs repl`` and the prompts of ``adverbs teach`` and ``adverbs label`` share one file,
``~/.adverbs_history`` (``$ADVERBS_HISTORY`` names another; an empty value keeps none). It is
written whole or not at all through :mod:`adverbs.io.atomic`, so two sessions ending at once leave
one's history or the other's, never a mixture or a stray temporary file.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

from adverbs.io.atomic import write_bytes

__all__ = ["HISTORY_LENGTH", "history_path", "load_history", "save_history"]

HISTORY_LENGTH = 1000


def history_path() -> Path | None:
    """Where the line history lives between sessions, or ``None`` to keep none."""
    configured = os.environ.get("ADVERBS_HISTORY")
    if configured is not None:
        return Path(configured) if configured.strip() else None
    return Path.home() / ".adverbs_history"


def load_history(readline, path: str | os.PathLike[str] | None) -> None:
    """Read ``path`` into ``readline``'s history; a missing or unreadable file is no history."""
    if path is None:
        return
    try:
        readline.read_history_file(str(path))
    except OSError:
        pass


def save_history(
    readline, path: str | os.PathLike[str] | None, length: int = HISTORY_LENGTH
) -> bool:
    """Replace ``path`` with the last ``length`` lines of ``readline``'s history.

    Readline writes its own format (GNU readline and libedit differ) only to a named file, so
    it writes into a private scratch folder, removed afterwards whatever happens, and the bytes
    then replace ``path`` atomically.

    Returns
    -------
    bool
        Whether the history was saved; an unwritable file costs the person only their history,
        never the session, so a failure is no exception.
    """
    if path is None:
        return False
    readline.set_history_length(length)
    try:
        with tempfile.TemporaryDirectory(prefix="adverbs-history.") as scratch:
            written = Path(scratch) / "history"
            readline.write_history_file(str(written))
            data = written.read_bytes()
        write_bytes(path, data)
    except OSError:
        return False
    return True
