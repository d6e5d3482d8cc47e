"""One writer per file: an exclusive ``flock`` held for as long as a process writes a journal.

Two ``adverbs label`` processes appending to one label file would each resume from what they
read at the start and then write the same pairs; a teaching session written by two processes
would interleave. :func:`acquire` opens the file (creating it and its folder if need be) and
takes an exclusive ``flock`` on it. When another process holds it, the error names that process
(its id and command line, read from ``/proc/locks`` and ``/proc/PID/cmdline`` where the system
has them), or, with ``wait``, the call says whom it waits for and blocks until the lock is
free. The lock goes with the process: a crash or ``kill -9`` releases it, so a stale lock never
stands in the way.

The lock is on the file itself, not on a lock file beside it, so nothing is left behind; after
the lock is taken the path is checked to still name the file locked (another process may have
removed an empty file it had created), and the open is tried again if not. Where Python has no
``fcntl`` (Windows) the file is opened without a lock.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from pathlib import Path

from adverbs.skills.core.errors import SkillError

try:
    import fcntl

    HAVE_FLOCK = True
except ImportError:  # a system without flock (Windows): files are opened, not locked
    HAVE_FLOCK = False

__all__ = ["FileLockedError", "acquire", "release", "lock_holder"]

_LONGEST_COMMAND = 160


class FileLockedError(SkillError):
    """Another process holds the lock on ``path``: ``pid`` and ``command`` when known."""

    def __init__(self, path: Path, holder: tuple[int, str] | None, hint: str = "") -> None:
        self.path = Path(path)
        self.pid: int | None = holder[0] if holder else None
        self.command: str | None = holder[1] if holder else None
        self.message = (
            f"{path} is being written by another process ({describe(holder)}); "
            f"one process at a time writes it" + (f"; {hint}" if hint else "")
        )
        super().__init__(self.message)


def describe(holder: tuple[int, str] | None) -> str:
    if holder is None:
        return "its process id could not be found"
    pid, command = holder
    return f"pid {pid}: {command}" if command else f"pid {pid}"


def _command(pid: int) -> str:
    try:
        raw = Path(f"/proc/{pid}/cmdline").read_bytes()
    except OSError:
        return ""
    words = [word.decode("utf-8", "replace") for word in raw.split(b"\0") if word]
    text = " ".join(words)
    return text if len(text) <= _LONGEST_COMMAND else text[: _LONGEST_COMMAND - 3] + "..."


def lock_holder(fd: int) -> tuple[int, str] | None:
    """``(pid, command line)`` of the process holding a ``flock`` on the file open as ``fd``,
    or ``None`` where the system does not say (no ``/proc/locks``)."""
    status = os.fstat(fd)
    wanted = (os.major(status.st_dev), os.minor(status.st_dev), status.st_ino)
    try:
        table = Path("/proc/locks").read_text()
    except OSError:
        return None
    for row in table.splitlines():
        # "1: FLOCK  ADVISORY  WRITE 2345 fe:00:2150849 0 EOF"; a "->" row is a waiter.
        fields = row.split()
        if len(fields) < 6 or fields[1] != "FLOCK" or "->" in fields:
            continue
        try:
            pid = int(fields[4])
            major, minor, inode = fields[5].split(":")
            where = (int(major, 16), int(minor, 16), int(inode))
        except ValueError:
            continue
        if where == wanted:
            return pid, _command(pid)
    return None


def _open(path: Path) -> tuple[int, bool]:
    flags = os.O_RDWR | os.O_APPEND | getattr(os, "O_CLOEXEC", 0)
    try:
        return os.open(path, flags | os.O_CREAT | os.O_EXCL, 0o666), True
    except FileExistsError:
        return os.open(path, flags), False


def _still_there(fd: int, path: Path) -> bool:
    try:
        named = os.stat(path)
    except FileNotFoundError:
        return False
    opened = os.fstat(fd)
    return (named.st_dev, named.st_ino) == (opened.st_dev, opened.st_ino)


def acquire(
    path: str | os.PathLike[str],
    wait: bool = False,
    waiting: Callable[[str], None] | None = None,
    hint: str = "",
) -> tuple[int, bool]:
    """Open ``path`` for appending and lock it; return the descriptor and whether it was created.

    Parameters
    ----------
    wait : bool
        Block until the holder lets go, instead of raising :class:`FileLockedError`.
    waiting : callable, optional
        Told, once, whom the call waits for.
    hint : str
        Ends the error's message (what the person can do instead).
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    while True:
        try:
            fd, created = _open(path)
        except FileNotFoundError:  # removed between the two opens: try again
            continue
        if not HAVE_FLOCK:
            return fd, created
        try:
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                holder = lock_holder(fd)
                if not wait:
                    raise FileLockedError(path, holder, hint) from None
                if waiting is not None:
                    waiting(
                        f"waiting for {path}, which another process is writing ({describe(holder)})"
                    )
                    waiting = None
                fcntl.flock(fd, fcntl.LOCK_EX)
        except BaseException:
            os.close(fd)
            raise
        if _still_there(fd, path):
            return fd, created
        os.close(fd)


def release(fd: int, path: str | os.PathLike[str], remove_if_empty: bool = False) -> None:
    """Unlock and close ``fd``; with ``remove_if_empty``, first remove the file if it is empty
    (one the lock created and nobody wrote to)."""
    try:
        if remove_if_empty and os.fstat(fd).st_size == 0 and _still_there(fd, Path(path)):
            os.unlink(path)
    finally:
        os.close(fd)  # closing the last descriptor releases the flock
