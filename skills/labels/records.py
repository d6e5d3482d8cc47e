"""What a label file holds, as values: a labelled pair, an answer of a person, every record a
file says something with, and the error a file that cannot be read gives (the file itself is
described and read in :mod:`adverbs.skills.labels.label_file`)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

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
]

REPEAT, WITHDRAWN, REJECTED, STUDY = "repeat", "withdrawn", "rejected", "study"
"""The kinds of comment record that say something to a reader (see the module docstring)."""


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
        return None if self.phrase is None else LabelledPair(self.phrase, self.tau, self.tau_prime)


@dataclass(frozen=True)
class LabelRecords:
    """What a label file says: the standing ``answers`` (one per pair, in file order), the
    standing ``repeats`` (consistency checks), the ``rejected`` attempts (their records, each
    with its ``line``), the ``study`` record (with its ``line``) or ``None``, and how many
    answers were ``withdrawn``."""

    answers: tuple[LabelAnswer, ...]
    repeats: tuple[LabelAnswer, ...]
    rejected: tuple[dict, ...]
    study: dict | None
    withdrawn: int

    @property
    def history(self) -> list[LabelAnswer]:
        """Every standing answer and repeat in the order given (the last is the one to undo)."""
        return sorted(self.answers + self.repeats, key=lambda answer: answer.line)
