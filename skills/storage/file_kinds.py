"""What a file is, in words: so that a command refuses to write over a file of another kind.

``adverbs fit --labels P01.jsonl --out P01.jsonl`` would replace a person's labels with a model,
``adverbs label --out notes.txt`` append labels to a text; every command that writes a file
people keep first asks :func:`file_kind` what is there and refuses, naming what it found,
unless it is a file of the kind the command writes (:func:`check_output_kind`). Nothing is
changed by looking: at most :data:`LARGEST_SNIFF` bytes are read, and every line is parsed
within the bounds of :mod:`adverbs.io.bounded_json`.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import adverbs.io.bounded_json as bounded_json
from adverbs.io.paths import OutputPathError
from adverbs.skills.storage.journal import JournalError, decode_line, is_cut_record

__all__ = ["FileKind", "file_kind", "check_output_kind"]

LARGEST_SNIFF = 16 * 2**20
"""Bytes read at most: the largest model file
(:data:`adverbs.grounding.model_file.MAX_FILE_BYTES`).
"""

TEACH_JOURNAL = "adverbs-teach-journal"
TRIAL_JOURNAL = "adverbs-experiment-trials"  # trials.jsonl of adverbs experiment
TEACH_TRANSCRIPT = "adverbs-teach-transcript"  # transcript.json, before the journal
MODEL = "adverbs-grounding"


@dataclass(frozen=True)
class FileKind:
    """``name`` for the program (``"missing"``, ``"empty"``, ``"labels"``, ``"model"``,
    ``"transcript"``, ``"checkpoint"``, ``"trials"``, ``"results"``, ``"zip"``, ``"pickle"``,
    ``"binary"``,
    ``"json"``, ``"json lines"``, ``"unreadable"``, ``"cut"`` (only a record cut short, which a
    journal's writer repairs), ``"text"``, ``"folder"``), ``description`` for a person."""

    name: str
    description: str


LABEL_RECORDS = ("same", "repeat", "withdrawn", "rejected")
"""The kinds of record of a label file besides its labelled pairs and its study record, each
naming the pair (``pair``, ``seed``) it is about (:mod:`adverbs.skills.labels.label_file`)."""
_LABELS = FileKind("labels", "a label file (labelled pairs, JSON Lines)")


def _is_label_record(record: dict) -> bool:
    kind = record.get("kind")
    if kind == "study":
        return {"order", "labeller", "seed"} <= set(record)
    return (kind in LABEL_RECORDS or record.get("same") is True) and "pair" in record


def _record_kind(record: dict, comment: bool) -> FileKind | None:
    # A label file's records other than its pairs: JSON Lines records with a kind, or '#'
    # lines in the older format.
    if _is_label_record(record):
        return _LABELS
    if comment:
        return None  # a note, or a comment of another kind: look further
    if {"phrase", "tau", "tau_prime"} <= set(record):
        return _LABELS
    if record.get("format") == TEACH_JOURNAL:
        return FileKind("transcript", "a teaching transcript written by 'adverbs teach'")
    if record.get("format") == TRIAL_JOURNAL:
        return FileKind("trials", "the trial journal of an 'adverbs experiment' run")
    if set(record) == {"config"} or {"index", "samples"} <= set(record):
        return FileKind("checkpoint", "a build checkpoint of 'adverbs build-skill'")
    return FileKind("json lines", "JSON Lines of another kind than the toolkit writes")


def _document_kind(text: str) -> FileKind | None:
    try:
        document = bounded_json.loads(text)
    except bounded_json.BoundedJSONError:
        return None
    if not isinstance(document, dict):
        return FileKind("json", "a JSON document of another kind than the toolkit writes")
    if document.get("format") == MODEL:
        return FileKind("model", "a model file written by 'adverbs fit'")
    if {"task", "methods", "per_trial"} <= set(document):
        return FileKind("results", "the results.json of an 'adverbs experiment' run")
    if document.get("format") == TEACH_TRANSCRIPT:
        return FileKind(
            "transcript",
            "a teaching transcript written by 'adverbs teach' (the "
            "transcript.json of earlier versions)",
        )
    return FileKind("json", "a JSON document of another kind than the toolkit writes")


def file_kind(path: str | Path) -> FileKind:
    """What ``path`` holds, judged from its first record (or, for one JSON document, all of it)."""
    path = Path(path)
    if path.is_dir():
        return FileKind("folder", "a folder")
    try:
        with open(path, "rb") as handle:
            data = handle.read(LARGEST_SNIFF)
    except FileNotFoundError:
        return FileKind("missing", "no file")
    if not data.strip():
        return FileKind("empty", "an empty file")
    if data[:1] == b"\x80" and data[1:2] <= b"\x05":
        return FileKind("pickle", "a pickle (binary data that can run code when loaded)")
    if data[:4] == b"PK\x03\x04":
        return FileKind("zip", "a zip archive (such as a skill file of 'adverbs build-skill')")
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as error:
        if error.start < len(data) - 3:  # not merely a character cut by the read limit
            return FileKind("binary", "binary data, not UTF-8 text")
        text = data[: error.start].decode("utf-8")
    lines = text.split("\n")
    for number, line in enumerate(lines, start=1):
        try:
            entry = decode_line(line.encode("utf-8"), number, path, non_finite=True)
        except JournalError as error:
            if number == len(lines) and is_cut_record(line.encode("utf-8")):
                return FileKind("cut", "a record cut off by an interrupted write, and nothing else")
            if line.lstrip().startswith("{"):
                kind = _document_kind(text)  # one JSON document over several lines
                where = f"{path}:{number}" + (f":{error.column}" if error.column else "")
                return kind or FileKind(
                    "unreadable",
                    f"a file whose line {number} cannot be read ({where}: {error.message})",
                )
            break
        if entry is None:
            continue
        kind = _record_kind(entry.record, entry.comment)
        if kind is not None:
            return kind
    count = len([line for line in lines if line.strip()])
    return FileKind(
        "text", "a one-line text file" if count == 1 else f"a text file of {count} lines"
    )


def check_output_kind(
    path: str | Path,
    option: str,
    writes: str,
    allowed: set[str],
    replaces: str | None = None,
    force: bool = False,
) -> FileKind:
    """Refuse to write ``path`` unless it is missing, empty or of a kind in ``allowed``.

    Parameters
    ----------
    option : str
        The option that named ``path`` (``--out``), for the message.
    writes : str
        What the command writes there ("a model file").
    replaces : str, optional
        The kind (in ``allowed``) that the command replaces, which it does only with
        ``force``: an existing model is kept unless ``--force`` is given.

    Raises
    ------
    adverbs.io.paths.OutputPathError
        Naming the file, what it looks like and what to do instead.
    """
    kind = file_kind(path)
    if kind.name in ("missing", "empty"):
        return kind
    if kind.name not in allowed:
        raise OutputPathError(
            f"{option} {path}: this is {kind.description}, not {writes}; "
            f"writing {writes} there would destroy it: choose another {option}"
        )
    if kind.name == replaces and not force:
        raise OutputPathError(
            f"{option} {path}: {kind.description} is there already; pass "
            f"--force to replace it, or choose another {option}"
        )
    return kind
