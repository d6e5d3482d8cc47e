"""What a label file holds, as values: a labelled pair, an answer of a person, every record a
file says something with, and the error a file that cannot be read gives (the file itself is
described and read in :mod:`adverbs.skills.labels.label_file`)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from adverbs.skills.core.errors import SkillError

__all__ = [
    "LabelFileError",
    "LabelledPair",
    "LabelAnswer",
    "LabelRecords",
    "REPEAT",
    "WITHDRAWN",
    "REJECTED",
    "STUDY",
    "SAME",
    "LABEL",
    "record_kind",
]

REPEAT, WITHDRAWN, REJECTED, STUDY, SAME = "repeat", "withdrawn", "rejected", "study", "same"
"""The kinds of record besides a labelled pair that say something to a reader (see
:mod:`adverbs.skills.labels.label_file`)."""
LABEL = "label"
"""What :func:`record_kind` calls a labelled pair, the one record without a ``kind``."""
_SPOKEN = (REPEAT, WITHDRAWN, REJECTED, STUDY, SAME)


def record_kind(record: dict[str, Any], comment: bool = False) -> str | None:
    """What one record of a label file is: :data:`LABEL`, one of the kinds that say something
    (:data:`SAME`, :data:`REPEAT`, :data:`WITHDRAWN`, :data:`REJECTED`, :data:`STUDY`), or
    ``None`` for a record that decides nothing (another ``kind``, a note).

    ``comment`` marks a ``#`` line of the older format, which held every record but the
    labelled pairs; there a "same" answer is a record with ``"same": true``.
    """
    kind = record.get("kind")
    if comment:
        if kind in _SPOKEN and kind != SAME:
            return str(kind)
        return SAME if record.get("same") is True else None
    if "kind" not in record:
        return LABEL
    return str(kind) if kind in _SPOKEN else None


class LabelFileError(SkillError, ValueError):
    """A label file that cannot be read: ``path`` and 1-based ``line`` say where."""

    def __init__(self, path: str | Path, line: int | None, message: str, column: int | None = None):
        self.path = str(path)
        self.line = line
        self.column = column
        self.message = message
        where = self.path if line is None else f"{self.path}:{line}"
        if column is not None:
            where += f":{column}"
        super().__init__(f"{where}: {message}")


@dataclass(frozen=True)
class LabelledPair:
    """One training tuple: ``phrase`` says how the execution of ``tau_prime`` differs from
    that of ``tau``; ``delta = tau_prime - tau``."""

    phrase: str
    tau: tuple[float, ...]
    tau_prime: tuple[float, ...]

    @property
    def delta(self) -> tuple[float, ...]:
        return tuple(b - a for a, b in zip(self.tau, self.tau_prime))


@dataclass(frozen=True)
class LabelAnswer:
    """One answer of a label file: a phrase, or ``phrase=None`` for a pair called "same".

    ``pair`` and ``seed`` are ``None`` in a file not written by ``adverbs label``; ``tau`` and
    ``tau_prime`` are ``None`` only for a "same" line of an old file that did not record them;
    ``seconds`` is the time the person took (``None`` when not recorded); ``repeat`` marks a
    consistency check's answer.
    """

    line: int
    phrase: str | None
    tau: tuple[float, ...] | None
    tau_prime: tuple[float, ...] | None
    pair: int | None = None
    seed: int | None = None
    labeller: str | None = None
    grammar: str | None = None
    seconds: float | None = None
    repeat: bool = False

    @property
    def labelled(self) -> LabelledPair | None:
        if self.phrase is None:
            return None
        # Only a "same" line of an old file lacks the pair it answered.
        assert self.tau is not None and self.tau_prime is not None, self
        return LabelledPair(self.phrase, self.tau, self.tau_prime)


@dataclass(frozen=True)
class LabelRecords:
    """What a label file says: the standing ``answers`` (one per pair, in file order), the
    standing ``repeats`` (consistency checks), the ``rejected`` attempts (their records, each
    with its ``line``), the ``study`` record (with its ``line``) or ``None``, and how many
    answers were ``withdrawn``; ``commented`` whether the file is of the older format, in which
    every record but a labelled pair was a ``#`` line (its first such record is one)."""

    answers: tuple[LabelAnswer, ...]
    repeats: tuple[LabelAnswer, ...]
    rejected: tuple[dict, ...]
    study: dict | None
    withdrawn: int
    commented: bool = False

    @property
    def history(self) -> list[LabelAnswer]:
        """Every standing answer and repeat in the order given (the last is the one to undo)."""
        return sorted(self.answers + self.repeats, key=lambda answer: answer.line)
