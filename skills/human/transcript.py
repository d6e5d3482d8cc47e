"""The transcript of a teaching session: a journal of everything shown and said, resumable.

``DIR/transcript.jsonl`` is a journal (:mod:`adverbs.skills.storage.journal`): one JSON record a
line, each appended and fsynced the moment it happens, so writing it costs the same for the 4,000th
line typed as for the first, and an interruption keeps everything said. The session folder is locked
while a session writes it. Records, by ``kind``::

    {"kind": "session", "format": "adverbs-teach-journal", "version": 2,
     "task": "ball-throw", "grammar": "ball-throw", "axes": ["speed", "height"],
     "task_space": {"names": [...], "low": [...], "high": [...], "units": [...]},
     "seed": 0, "target": [3.1, -5.0] or null, "target_source": "drawn" | "given" | "unknown",
     "start": [2.0, 3.0], "grounding": {"source": "file" | "simulated labels", ...},
     "update": "asg" | "halving" | "projected", "started_at": "..."}
    {"kind": "execution", "execution": 0, "tau": [...], "result": [...], "summary": "...",
     "picture": "step-00.png" or null, "error": 0.31 or null, "converged": false or null,
     "at": "..."}
    {"kind": "phrase", "execution": 0, "text": "fastr", "accepted": false,
     "error": {"kind": "UnknownWordError", "message": "...", "column": 1}, "at": "..."}
    {"kind": "phrase", "execution": 0, "text": "a little faster", "accepted": true,
     "meaning": "1·faster", "raw": ["1", "0"], "vector": [0.333, 0.0],
     "delta_tau": [...], "next_tau": [...], "at": "..."}
    {"kind": "end", "status": "good" | "reached" | "quit" | "end of input" | "interrupted"
                              | "step limit" | "failed", "corrections": 2, "at": "..."}
    {"kind": "resumed", "execution": 3, "at": "..."}

The first record is the session's; a phrase record belongs to the execution it names (a
rejected phrase, one that is not UTF-8 included, with its error; the accepted one with its
meaning and the step it gave); ``"failed"`` ends a session stopped by an error. A session
stopped otherwise than by ``good`` or the target can be continued: a later session record
``resumed`` says from which execution (:mod:`adverbs.skills.human.teach`).

:func:`read_transcript` folds the records into one document: the session's fields, then
``started_at``, ``updated_at``, ``status`` (the last end's, ``"in progress"`` when the last run
never ended), ``corrections``, ``runs`` (each run's start and end) and ``steps``, one per
execution with its ``phrases`` in order and its ``verdict`` (``"corrected"``, or for the last
one how the session ended).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from adverbs.skills.core.errors import SkillError
from adverbs.skills.storage.file_kinds import check_output_kind
from adverbs.skills.storage.journal import JournalError, JsonLinesJournal, now, read_journal

__all__ = [
    "Transcript",
    "TranscriptError",
    "read_transcript",
    "TRANSCRIPT",
    "FORMAT",
    "VERSION",
    "ENDED_WELL",
]

TRANSCRIPT = "transcript.jsonl"
OLD_TRANSCRIPT = "transcript.json"
FORMAT = "adverbs-teach-journal"
VERSION = 2
ENDED_WELL = ("good", "reached")
"""The ends of a session that finish it: it is not continued."""
COMPARED = (
    "task",
    "grammar",
    "axes",
    "task_space",
    "seed",
    "target",
    "target_source",
    "start",
    "update",
    "grounding",
)
"""The session fields a rerun must repeat to continue a session."""


class TranscriptError(SkillError, ValueError):
    """A session folder that cannot be written or continued, or a malformed transcript."""


def _new_document(header: dict[str, Any]) -> dict[str, Any]:
    fields = {k: v for k, v in header.items() if k not in ("kind", "format", "version")}
    return {
        "format": FORMAT,
        "version": VERSION,
        **fields,
        "updated_at": header.get("started_at"),
        "status": "in progress",
        "corrections": 0,
        "runs": [{"started_at": header.get("started_at"), "status": "in progress"}],
        "steps": [],
    }


def _apply(document: dict[str, Any], record: dict[str, Any]) -> None:
    """Fold one record (after the session's) into ``document``."""
    kind = record.get("kind")
    document["updated_at"] = record.get("at", document["updated_at"])
    fields = {k: v for k, v in record.items() if k != "kind"}
    if kind == "execution":
        fields.pop("at", None)
        document["steps"].append({**fields, "phrases": [], "verdict": None})
    elif kind == "phrase":
        steps = document["steps"]
        number = fields.pop("execution", len(steps) - 1)
        step = next((s for s in reversed(steps) if s.get("execution") == number), None)
        if step is None:
            raise ValueError(
                f"a phrase about execution {number!r}, which the transcript does not hold"
            )
        step["phrases"].append(fields)
        if fields.get("accepted"):
            step["verdict"] = "corrected"
            document["corrections"] += 1
    elif kind == "end":
        document["status"] = fields.get("status")
        document["runs"][-1]["status"] = fields.get("status")
        document["runs"][-1]["ended_at"] = fields.get("at")
        if document["steps"] and document["steps"][-1]["verdict"] is None:
            document["steps"][-1]["verdict"] = fields.get("status")
    elif kind == "resumed":
        document["status"] = "in progress"
        document["runs"].append(
            {
                "started_at": fields.get("at"),
                "status": "in progress",
                "execution": fields.get("execution"),
            }
        )
        if document["steps"] and document["steps"][-1]["verdict"] != "corrected":
            document["steps"][-1]["verdict"] = None


def fold(entries, path: Path) -> dict[str, Any]:
    """The document of a transcript's entries (see the module docstring)."""
    records = [entry for entry in entries if not entry.comment]
    if not records:
        raise TranscriptError(f"{path}: the transcript holds no record")
    first = records[0]
    if first.record.get("kind") != "session" or first.record.get("format") != FORMAT:
        raise TranscriptError(
            f"{path}:{first.line}: the first record of a teaching transcript "
            f'is its session ({{"kind": "session", "format": '
            f'"{FORMAT}", ...}}); this file is something else'
        )
    if first.record.get("version") != VERSION:
        raise TranscriptError(
            f"{path}:{first.line}: a transcript of version "
            f"{first.record.get('version')!r}; this version reads {VERSION}"
        )
    document = _new_document(first.record)
    for entry in records[1:]:
        try:
            _apply(document, entry.record)
        except (ValueError, TypeError, KeyError, AttributeError) as error:
            raise TranscriptError(f"{path}:{entry.line}: {error}") from None
    return document


def read_transcript(path: str | Path) -> dict[str, Any]:
    """The folded document of a session folder's transcript (or of the file itself)."""
    path = Path(path)
    if path.is_dir():
        path = path / TRANSCRIPT
    try:
        entries = read_journal(path)
    except JournalError as error:
        raise TranscriptError(str(error)) from None
    return fold(entries, path)


def _differences(recorded: dict[str, Any], header: dict[str, Any]) -> list[str]:
    return [
        f"{key} {recorded.get(key)!r} there, {header.get(key)!r} now"
        for key in COMPARED
        if recorded.get(key) != header.get(key)
    ]


class Transcript:
    """A session's transcript, open for appending under the folder's lock.

    Use :meth:`open`. ``document`` is the folded transcript, kept up to date as records are
    appended; ``resumed`` says whether the folder held a session this one continues.
    """

    def __init__(self, journal: JsonLinesJournal, document: dict[str, Any], resumed: bool):
        self.journal = journal
        self.document = document
        self.resumed = resumed

    @property
    def path(self) -> Path:
        return self.journal.path

    @property
    def steps(self) -> list[dict[str, Any]]:
        return self.document["steps"]

    @classmethod
    def open(cls, folder: str | Path, header: dict[str, Any]) -> Transcript:
        """Start a session in ``folder``, or continue the one there.

        Raises
        ------
        TranscriptError
            The folder holds a finished session, one with other settings (the message says
            which and how to continue it), pictures of a session without its transcript, or
            a transcript of an earlier version.
        adverbs.skills.storage.file_lock.FileLockedError
            Another session is writing the folder.
        """
        folder = Path(folder)
        if (folder / OLD_TRANSCRIPT).exists():
            raise TranscriptError(
                f"{folder} holds the {OLD_TRANSCRIPT} of an earlier version of "
                f"'adverbs teach', which cannot be continued; choose another "
                f"--out"
            )
        journal = JsonLinesJournal(folder / TRANSCRIPT).lock(
            hint="choose another --out, or wait for that session to end"
        )
        try:
            check_output_kind(journal.path, "--out", "a teaching transcript", {"transcript", "cut"})
            try:
                entries, _ = journal.recover()
            except JournalError as error:
                raise TranscriptError(str(error)) from None
            if not [entry for entry in entries if not entry.comment]:
                return cls._start(journal, folder, header)
            document = fold(entries, journal.path)
            cls._check_continuable(document, folder, header)
        except BaseException:
            journal.close()
            raise
        transcript = cls(journal, document, resumed=True)
        transcript._append(
            {"kind": "resumed", "execution": len(document["steps"]) - 1, "at": now()}
        )
        return transcript

    @classmethod
    def _start(cls, journal: JsonLinesJournal, folder: Path, header: dict[str, Any]):
        pictures = sorted(p.name for p in folder.glob("step-*.png"))
        if pictures or (folder / "current.png").exists():
            raise TranscriptError(
                f"{folder} holds pictures of a teaching session "
                f"({', '.join(pictures[:3]) or 'current.png'}...) but no "
                f"{TRANSCRIPT}; they would be overwritten: choose another --out"
            )
        record = {
            "kind": "session",
            "format": FORMAT,
            "version": VERSION,
            **header,
            "started_at": now(),
        }
        transcript = cls(journal, _new_document(record), resumed=False)
        journal.append(record)
        return transcript

    @staticmethod
    def _check_continuable(document: dict[str, Any], folder: Path, header: dict[str, Any]):
        if document["status"] in ENDED_WELL:
            raise TranscriptError(
                f"{folder} holds a session that ended well ({document['status']}, after "
                f"{document['corrections']} correction(s)); choose another --out"
            )
        differences = _differences(document, header)
        if differences:
            raise TranscriptError(
                f"{folder} holds a session with other settings ({'; '.join(differences)}); "
                f"to continue it, rerun its command (the same task, --seed, --target or "
                f"--no-target, --start and --model); or choose another --out"
            )

    def close(self) -> None:
        self.journal.close()

    def _append(self, record: dict[str, Any], sync: bool = True) -> None:
        self.journal.append(record, sync=sync)
        _apply(self.document, record)

    def execution(self, record: dict[str, Any]) -> None:
        """Record an execution shown to the person."""
        self._append({"kind": "execution", **record, "at": now()})

    def phrase(self, record: dict[str, Any]) -> None:
        """Record a line the person typed about the latest execution.

        A rejected line changes nothing in the session, so it is written at once but forced to
        disk with the next record that does (see :meth:`JsonLinesJournal.append`).
        """
        self._append(
            {"kind": "phrase", "execution": self.steps[-1]["execution"], **record, "at": now()},
            sync=bool(record.get("accepted")),
        )

    def finish(self, status: str) -> None:
        """Record how the session (this run of it) ended."""
        self._append(
            {
                "kind": "end",
                "status": status,
                "corrections": self.document["corrections"],
                "at": now(),
            }
        )
