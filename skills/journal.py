"""Append-only JSON Lines files that survive an interruption (label files, build checkpoints).

A document rewritten whole (a teaching transcript, results) goes through
:mod:`adverbs.atomic`; a file that only ever grows is a journal: one record per line, flushed
and fsynced the moment it is given. A crash can at worst cut the last line short;
:meth:`JsonLinesJournal.recover` finds such a line, drops it with a warning and leaves the file
ready for the next append.

A journal line may also be a *comment*: ``#`` and a space, then a JSON object. Readers of plain
JSON Lines that skip ``#`` lines (the label files of :mod:`adverbs.skills.labels` do) ignore it,
while the journal keeps it as a record of its own, so a decision that is not a data row (a pair a
person saw no difference in) survives a rerun too. A ``#`` line that holds no JSON (a note typed
into the file) is kept as an empty comment.
"""

from __future__ import annotations

import json
import os
import signal
import threading
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Iterable

from adverbs.skills.errors import SkillError

COMMENT = b"# "


class JournalError(SkillError, ValueError):
    """A journal file holds something other than one JSON object per line."""

    def __init__(self, path: Path, line: int, message: str) -> None:
        self.path, self.line, self.message = path, line, message
        super().__init__(f"{path}:{line}: {message}")


@dataclass(frozen=True)
class Entry:
    """One line of a journal: its 1-based ``line``, its ``record`` and whether it is a comment."""

    line: int
    record: dict[str, Any]
    comment: bool = False


class JsonLinesJournal:
    """An append-only JSON Lines file whose every record is on disk once ``append`` returns.

    Parameters
    ----------
    path : path
        The file; it and its folder are created by the first append.
    """

    def __init__(self, path: str | os.PathLike[str]) -> None:
        self.path = Path(path)

    def recover(self) -> tuple[list[Entry], list[str]]:
        """Read every complete line and repair a cut-off last line.

        Returns
        -------
        entries : list of Entry
            The records and comments in file order.
        warnings : list of str
            One message per repair made (a partially written last line dropped, a missing final
            newline added).

        Raises
        ------
        JournalError
            A line other than the last is not a JSON object: the file was edited or is not a
            journal, and guessing would lose data, so nothing is changed.
        """
        if not self.path.exists():
            return [], []
        data = self.path.read_bytes()
        lines = data.split(b"\n")
        tail = lines.pop()  # after the last newline: b"" for a clean file
        records: list[Entry] = []
        for number, raw in enumerate(lines, start=1):
            if not raw.strip():
                continue
            try:
                records.append(self._decode(raw, number))
            except JournalError:
                if not raw.lstrip().startswith(b"#"):
                    raise
                # A comment in words, written by a person editing the file: kept, not read.
                records.append(Entry(number, {}, comment=True))
        warnings: list[str] = []
        if tail.strip():
            number = len(lines) + 1
            try:
                record = self._decode(tail, number)
            except JournalError:
                keep = len(data) - len(tail)
                with open(self.path, "r+b") as handle:
                    handle.truncate(keep)
                    handle.flush()
                    os.fsync(handle.fileno())
                warnings.append(
                    f"{self.path}:{number}: dropped a partially written last line "
                    f"({len(tail)} bytes); the record it held was never complete"
                )
            else:
                records.append(record)
                with open(self.path, "ab") as handle:
                    handle.write(b"\n")
                    handle.flush()
                    os.fsync(handle.fileno())
                warnings.append(f"{self.path}:{number}: added the missing final newline")
        return records, warnings

    def _decode(self, raw: bytes, number: int) -> Entry:
        comment = raw.lstrip().startswith(b"#")
        if comment:
            raw = raw.lstrip()[1:]
        try:
            record = json.loads(raw.decode("utf-8"))
        except (UnicodeDecodeError, json.JSONDecodeError) as error:
            column = getattr(error, "colno", None)
            where = f", column {column}" if column else ""
            raise JournalError(self.path, number, f"not a JSON line{where}: {error}") from None
        if not isinstance(record, dict):
            raise JournalError(self.path, number, "a line must hold one JSON object")
        return Entry(number, record, comment)

    def append(self, record: dict[str, Any], comment: bool = False) -> None:
        """Append one record (as a comment line if ``comment``); return once it is on disk."""
        self.extend([record], comment=comment)

    def extend(self, records: Iterable[dict[str, Any]], comment: bool = False) -> None:
        prefix = COMMENT.decode() if comment else ""
        text = "".join(prefix + json.dumps(r, ensure_ascii=False) + "\n" for r in records)
        created = not self.path.exists()
        self.path.parent.mkdir(parents=True, exist_ok=True)
        with _interrupts_deferred():
            with open(self.path, "ab") as handle:
                handle.write(text.encode("utf-8"))
                handle.flush()
                os.fsync(handle.fileno())
            if created:
                _fsync_folder(self.path.parent)


@contextmanager
def _interrupts_deferred():
    """Hold Ctrl-C back while a record is written, so it lands whole or not at all.

    The interrupt is delivered as soon as the block ends.
    """
    if threading.current_thread() is not threading.main_thread() or not hasattr(
        signal, "pthread_sigmask"
    ):
        yield
        return
    previous = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, previous)


def _fsync_folder(folder: Path) -> None:
    try:
        fd = os.open(folder, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)
