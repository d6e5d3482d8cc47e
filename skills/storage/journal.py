"""Append-only JSON Lines files that survive an interruption and have one writer at a time.

Label files, teaching transcripts and build checkpoints are journals: a file that only ever
grows, one JSON object per line (:mod:`adverbs.skills.storage.journal_lines` says what a line is),
each record written the moment it is given and forced to disk (fsync) with it, or, for records that
change nothing (a phrase the grammar rejected), within a second (:meth:`JsonLinesJournal.append`).
Appending costs the same however long the file is. A document rewritten whole (results, a model
file) goes through :mod:`adverbs.io.atomic`.

*The last line.* A crash can at worst cut the last record short. :meth:`JsonLinesJournal.recover`
drops such a line only when it is the beginning of a record the journal writes
(:func:`~adverbs.skills.storage.journal_lines.is_cut_record`); a whole record or a note that only
lacks its line feed gets one; anything else (text no record begins with) is left as it is and the
file refused, since it is not the toolkit's to delete.

*One writer.* :meth:`JsonLinesJournal.lock` takes an exclusive ``flock`` on the file for as
long as the journal is open; a second writer is refused at once with the process that holds it
(:mod:`adverbs.skills.storage.file_lock`), or waits.
"""

from __future__ import annotations

import os
import signal
import threading
import time
from collections.abc import Callable, Iterable
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from adverbs.skills.storage.file_lock import acquire, release
from adverbs.skills.storage.journal_lines import (
    COMMENT,
    Entry,
    JournalError,
    decode_line,
    is_cut_record,
    iter_journal,
    now,
    read_journal,
    record_line,
    split_entries,
)

__all__ = [
    "JsonLinesJournal",
    "Entry",
    "JournalError",
    "COMMENT",
    "now",
    "record_line",
    "decode_line",
    "is_cut_record",
    "iter_journal",
    "read_journal",
]

LONGEST_UNSYNCED = 1.0
"""Seconds a record appended without ``sync`` waits at most before it is forced to disk."""


class JsonLinesJournal:
    """An append-only JSON Lines file whose every record is written once ``append`` returns
    (and on disk, unless appended with ``sync=False``; then within a second).

    Parameters
    ----------
    path : path
        The file; it and its folder are created by :meth:`lock` or the first append.
    non_finite : bool
        Whether records may hold NaN and infinities (written and read as Python's JSON does).
    """

    def __init__(self, path: str | os.PathLike[str], non_finite: bool = False) -> None:
        self.path = Path(path)
        self.non_finite = non_finite
        self._fd: int | None = None
        self._created = False
        self._unsynced = False
        self._synced_at = 0.0

    # One writer ---------------------------------------------------------------------------

    def lock(
        self, wait: bool = False, waiting: Callable[[str], None] | None = None, hint: str = ""
    ) -> JsonLinesJournal:
        """Hold an exclusive lock on the file until :meth:`close` (creating it if need be).

        Raises
        ------
        adverbs.skills.storage.file_lock.FileLockedError
            Another process holds it and ``wait`` is false; the message names that process
            and ends with ``hint`` (what to do instead).
        """
        if self._fd is None:
            self._fd, self._created = acquire(self.path, wait=wait, waiting=waiting, hint=hint)
        return self

    def close(self) -> None:
        """Release the lock; a file the lock created and nothing was written to is removed."""
        if self._fd is not None:
            self._sync()
            fd, self._fd = self._fd, None
            release(fd, self.path, remove_if_empty=self._created)

    def __enter__(self) -> JsonLinesJournal:
        return self

    def __exit__(self, *exc_info) -> None:
        self.close()

    # Reading and repair -------------------------------------------------------------------

    def recover(self) -> tuple[list[Entry], list[str]]:
        """Read every line and repair the last one if a crash cut it short.

        Returns
        -------
        entries : list of Entry
            The records and comments in file order.
        warnings : list of str
            One message per repair made (a partially written last line dropped, a missing final
            line feed added).

        Raises
        ------
        JournalError
            A line is not a JSON object (or a comment), or the last line is text that no
            record begins with: the file was edited or is not a journal, and guessing would
            lose data, so nothing is changed.
        """
        if not self.path.exists():
            return [], []
        data = self.path.read_bytes()
        entries, tail = split_entries(data, self.path, self.non_finite)
        warnings: list[str] = []
        if not tail.strip():
            return entries, warnings
        number = data.count(b"\n") + 1
        if is_cut_record(tail):
            with open(self.path, "r+b") as handle:
                handle.truncate(len(data) - len(tail))
                handle.flush()
                os.fsync(handle.fileno())
            warnings.append(
                f"{self.path}:{number}: dropped a partially written last line "
                f"({len(tail)} bytes); the record it held was never complete"
            )
            return entries, warnings
        try:
            entry = decode_line(tail, number, self.path, self.non_finite)
        except JournalError as error:
            raise JournalError(
                self.path,
                number,
                f"the last line has no line end and is not a "
                f"record this toolkit writes ({error.message}); it was left as it "
                f"is: end it with a line feed or remove it",
            ) from None
        assert entry is not None  # the tail is not blank
        self._write(b"\n")
        entries.append(entry)
        if entry.comment and not entry.record:
            warnings.append(f"{self.path}:{number}: kept a note without a line end and ended it")
        else:
            warnings.append(f"{self.path}:{number}: added the missing final newline")
        return entries, warnings

    # Writing ------------------------------------------------------------------------------

    def append(self, record: dict[str, Any], comment: bool = False, sync: bool = True) -> None:
        """Append one record (as a comment line if ``comment``).

        The record is written before this returns, so it survives the process (Ctrl-C, a
        crash, ``kill -9``); with ``sync`` it is also forced to disk (fsync), so it survives
        the machine. Without ``sync`` (a record that changes nothing, appended many times a
        second) it is forced to disk with the next synced record, at :meth:`close`, or once a
        second at the most, which keeps a journal of thousands of such lines cheap.
        """
        self.extend([record], comment=comment, sync=sync)

    def extend(
        self, records: Iterable[dict[str, Any]], comment: bool = False, sync: bool = True
    ) -> None:
        self._write(b"".join(record_line(r, comment, self.non_finite) for r in records), sync)

    def _write(self, data: bytes, sync: bool = True) -> None:
        with _interrupts_deferred():
            if self._fd is not None:
                _write_all(self._fd, data)
                self._unsynced = True
                if sync or time.monotonic() - self._synced_at > LONGEST_UNSYNCED:
                    self._sync()
                return
            created = not self.path.exists()
            self.path.parent.mkdir(parents=True, exist_ok=True)
            fd = os.open(self.path, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o666)
            try:
                _write_all(fd, data)
                os.fsync(fd)
            finally:
                os.close(fd)
            if created:
                _fsync_folder(self.path.parent)

    def _sync(self) -> None:
        if self._fd is not None and self._unsynced:
            os.fsync(self._fd)
            if self._created and self._synced_at == 0.0:
                _fsync_folder(self.path.parent)  # the new file's name, too
            self._unsynced = False
            self._synced_at = time.monotonic()


def _write_all(fd: int, data: bytes) -> None:
    view = memoryview(data)
    while view:
        view = view[os.write(fd, view) :]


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
