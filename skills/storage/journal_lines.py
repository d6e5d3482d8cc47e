"""One line of a journal: how a record is written as a line and how a line is read back.

*A line* ends at a line feed and nowhere else, for the writer and for every reader (JSON Lines;
Python's ``str.splitlines`` also splits at U+0085, U+2028 and other characters, which a JSON
string may hold). The writer also escapes those characters and every other control character
as ``\\uXXXX`` (:func:`record_line`), so that the file reads the same whichever way it is
split, and shows the same in a terminal as in an editor.

*A record* is read within bounds (:func:`adverbs.io.bounded_json.loads`: nesting at most 16
deep, integers of at most 20 digits, no NaN); a line beyond them is refused with the file,
line and the key that holds the value, never a ``RecursionError`` or a hang.

*A comment* is ``#`` and a space, then a JSON object: a record of its own, which readers of
plain JSON Lines that skip ``#`` lines ignore (a decision that is not a data row, such as a
pair a person saw no difference in; its ``kind`` says what it is). A ``#`` line that holds no
JSON object is a note in words, kept and read as an empty comment.

*A cut record.* :func:`is_cut_record` tells the beginning of a record :func:`record_line`
wrote, cut short by a crash (``{"`` or ``# {"`` and a JSON text cut short,
:func:`adverbs.io.bounded_json.is_prefix`), from text no record begins with. Readers that do not
repair (:func:`iter_journal`) refuse a cut-off last line; :mod:`adverbs.skills.storage.journal`'s
writer drops it.
"""

from __future__ import annotations

import codecs
import json
import os
import re
from collections.abc import Iterator
from dataclasses import dataclass
from datetime import datetime, timezone
from pathlib import Path
from typing import Any

import adverbs.io.bounded_json as bounded_json
from adverbs.skills.core.errors import SkillError

__all__ = [
    "Entry",
    "JournalError",
    "now",
    "record_line",
    "decode_line",
    "is_cut_record",
    "split_entries",
    "iter_journal",
    "read_journal",
]

COMMENT = "# "
"""What begins a comment line of a journal."""

# The characters that end a line for str.splitlines (beyond those JSON escapes itself), the
# other C1 controls and DEL, and the bidirectional controls.
_ESCAPED = re.compile("[\x7f-\x9f\u061c\u200e\u200f\u2028-\u202e\u2066-\u2069]")


class JournalError(SkillError, ValueError):
    """A journal file holds something other than one JSON object per line."""

    def __init__(self, path: Path, line: int, message: str, column: int | None = None) -> None:
        self.path, self.line, self.message, self.column = path, line, message, column
        where = f"{path}:{line}" + (f":{column}" if column else "")
        super().__init__(f"{where}: {message}")


@dataclass(frozen=True)
class Entry:
    """One line of a journal: its 1-based ``line``, its ``record`` and whether it is a comment
    (a note in words is a comment with an empty record)."""

    line: int
    record: dict[str, Any]
    comment: bool = False


def now() -> str:
    """The time a record is written, as its ``at`` or ``labelled_at`` field: UTC, seconds."""
    return datetime.now(timezone.utc).isoformat(timespec="seconds")


def record_line(record: dict[str, Any], comment: bool = False, non_finite: bool = False) -> bytes:
    """One journal line for ``record``: JSON, controls escaped, ending in a line feed.

    NaN and infinities raise ``ValueError`` unless ``non_finite`` (written as ``NaN``,
    ``Infinity``, as Python's JSON does).
    """
    text = json.dumps(record, ensure_ascii=False, allow_nan=non_finite)
    text = _ESCAPED.sub(lambda match: f"\\u{ord(match.group()):04x}", text)
    return ((COMMENT if comment else "") + text + "\n").encode("utf-8")


def _unreadable(value, key: str = "") -> tuple[str, str] | None:
    """The key and description of the first value the bounded reader refused, if any."""
    if isinstance(value, bounded_json.Unreadable):
        return key, value.what
    items = (
        value.items()
        if isinstance(value, dict)
        else (enumerate(value) if isinstance(value, list) else ())
    )
    for name, item in items:
        found = _unreadable(item, f"{key}[{name!r}]" if key or isinstance(name, int) else name)
        if found:
            return found
    return None


def decode_line(raw: bytes, number: int, path: Path, non_finite: bool = False) -> Entry | None:
    """The entry of one line (without its line feed), ``None`` for a blank line; NaN and
    infinities are refused unless ``non_finite``.

    Raises
    ------
    JournalError
        The line is not UTF-8, not a JSON object, beyond the bounds or holds a number beyond
        them (a comment is held to the bounds only when it holds JSON).
    """
    stripped = raw.strip()
    if not stripped:
        return None
    comment = stripped.startswith(b"#")
    body = stripped[1:] if comment else stripped
    offset = len(raw) - len(raw.lstrip()) + (1 if comment else 0)
    note = Entry(number, {}, comment=True)
    try:
        text = body.decode("utf-8")
    except UnicodeDecodeError as error:
        if comment:
            return note
        raise JournalError(
            path,
            number,
            f"not UTF-8 text (byte 0x{body[error.start]:02x})",
            offset + error.start + 1,
        ) from None
    try:
        record = bounded_json.loads(text, non_finite=non_finite)
    except bounded_json.BoundedJSONError as error:
        if comment and not error.bound:
            return note
        column = None if error.column is None else offset + error.column
        message = error.message if error.bound else f"not a JSON object: {error.message}"
        raise JournalError(path, number, message, column) from None
    if not isinstance(record, dict):
        if comment:
            return note
        raise JournalError(path, number, "each line must be a JSON object")
    found = _unreadable(record)
    if found:
        key, what = found
        raise JournalError(path, number, f"{key!r} holds {what}")
    return Entry(number, record, comment)


def is_cut_record(tail: bytes) -> bool:
    """Whether ``tail`` (a last line without line feed) is the start of a record written by
    :func:`record_line`, cut short."""
    try:
        text = codecs.getincrementaldecoder("utf-8")().decode(tail, final=False)
    except UnicodeDecodeError:
        return False
    if text.startswith("#"):
        text = text[1:].lstrip(" ")
        if not text:
            return True
    return text.startswith("{") and bounded_json.is_prefix(text)


def split_entries(data: bytes, path: Path, non_finite: bool) -> tuple[list[Entry], bytes]:
    """The entries of every line of ``data`` that ends in a line feed, and what follows the
    last line feed (``b""`` for a clean file)."""
    lines = data.split(b"\n")
    tail = lines.pop()  # after the last line feed: b"" for a clean file
    entries = []
    for number, raw in enumerate(lines, start=1):
        entry = decode_line(raw, number, path, non_finite)
        if entry is not None:
            entries.append(entry)
    return entries, tail


def _cut_error(path: Path, number: int) -> JournalError:
    return JournalError(
        path,
        number,
        "the last line has no line end and holds part of a record "
        "only, so its write was cut off; running the command that wrote the file "
        "again drops it",
    )


def iter_journal(path: str | os.PathLike[str], non_finite: bool = False) -> Iterator[Entry]:
    """Every entry of the journal at ``path`` in file order, without changing the file.

    A whole last record without its line feed counts; one cut short raises
    :class:`JournalError` when reached, as does any line that is not a JSON object (or a
    comment), so a reader checking records as they come reports the first fault of the file.
    """
    path = Path(path)
    data = path.read_bytes()
    lines = data.split(b"\n")
    tail = lines.pop()
    for number, raw in enumerate(lines, start=1):
        entry = decode_line(raw, number, path, non_finite)
        if entry is not None:
            yield entry
    if tail.strip():
        number = len(lines) + 1
        if is_cut_record(tail):
            raise _cut_error(path, number)
        entry = decode_line(tail, number, path, non_finite)
        if entry is not None:
            yield entry


def read_journal(path: str | os.PathLike[str], non_finite: bool = False) -> list[Entry]:
    """:func:`iter_journal` as a list."""
    return list(iter_journal(path, non_finite))
