"""A label file's records as plain dictionaries, whichever format it is in, and a copy of a file
of the older format (``#`` lines) in JSON Lines.

:func:`label_records` reads every record of a label file in order, a ``#`` line of the older
format as the record of its own ``kind`` it stands for (a "same" answer as
``{"kind": "same", ...}``, a note in words as ``{"kind": "note", "text": ...}``), so that a
reader sees one format. It checks what the journal checks (one JSON object a line, within the
bounds; a cut-off last line refused), not what the records say: :mod:`label_file` does that.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from adverbs.io.atomic import write_bytes
from adverbs.skills.labels.records import SAME, LabelFileError
from adverbs.skills.storage.journal import JournalError, decode_line, is_cut_record, record_line

__all__ = ["label_records", "convert_label_file", "NOTE"]

NOTE = "note"
"""The kind of record a ``#`` line of words of the older format becomes."""


def label_records(path: str | Path) -> list[dict[str, Any]]:
    """Every record of the label file ``path`` in file order, each with its 1-based ``line``.

    Raises
    ------
    LabelFileError
        The file cannot be read, a line is not a JSON object (or lies beyond the bounds), or the
        last line is cut off; the message names the line.
    """
    path = Path(path)
    try:
        data = path.read_bytes()
    except OSError as error:
        raise LabelFileError(path, None, f"cannot read the label file ({error.strerror})") from None
    lines = data.split(b"\n")
    records = []
    for number, raw in enumerate(lines, start=1):
        try:
            entry = decode_line(raw, number, path)
        except JournalError as error:
            raise LabelFileError(path, error.line, error.message, error.column) from None
        if entry is None:
            continue
        if number == len(lines) and is_cut_record(raw):
            raise LabelFileError(path, number, "the last line is cut off (an interrupted write)")
        record = dict(entry.record)
        if entry.comment and not record:
            text = raw.strip()[1:].strip().decode("utf-8", errors="replace")
            record = {"kind": NOTE, "text": text}
        elif entry.comment and "kind" not in record and record.get("same") is True:
            record = {"kind": SAME, **record}
        elif entry.comment and "kind" not in record:
            record = {"kind": NOTE, **record}
        records.append({"line": number, **record})
    return records


def convert_label_file(source: str | Path, destination: str | Path) -> int:
    """Write the records of the label file ``source`` to ``destination`` as JSON Lines, one
    object a line (:func:`label_records`, without their ``line``); returns how many.

    ``source`` is left as it is; ``destination`` must not exist (nothing is overwritten) and is
    written whole or not at all.

    Raises
    ------
    LabelFileError
        ``source`` cannot be read (see :func:`label_records`), or ``destination`` exists.
    """
    destination = Path(destination)
    if destination.exists():
        raise LabelFileError(destination, None, "exists already; choose another destination")
    records = label_records(source)
    data = b"".join(
        record_line({name: value for name, value in record.items() if name != "line"})
        for record in records
    )
    write_bytes(destination, data)
    return len(records)
