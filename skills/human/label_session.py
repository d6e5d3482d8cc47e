"""A label file open for labelling: locked, repaired, checked, and appended to one answer at a time.

``adverbs label`` collects answers through :class:`LabelSession`, and so can any other front
end (a web page): the session holds the file's exclusive lock from :meth:`LabelSession.open` to
:meth:`LabelSession.close`, so a second writer is refused naming the first (or waits), and
every method that changes the file appends one record and returns once it is on disk.

Records (see :mod:`adverbs.skills.label_file` for the fields a reader checks)::

    {"phrase": "much higher", "tau": [...], "tau_prime": [...], "delta": [...],
     "grammar": "ball-throw", "axes": ["speed", "height"],
     "pair": 3, "seed": 0, "labeller": "P01", "labelled_at": "..."}
    # {"kind": "same", "same": true, "pair": 4, "seed": 0, "labeller": "P01", "labelled_at": "...",
       "tau": [...], "tau_prime": [...], "grammar": "ball-throw", "axes": [...]}
    # {"kind": "rejected", "pair": 5, "seed": 0, "text": "fastr", "error": {...}, ...}

A comment of any ``kind`` but ``same`` (:meth:`LabelSession.add_comment`: a rejected attempt,
a remark) is kept in the file and decides nothing, so readers never need to know it.

*Which pairs.* The pairs come from the seed alone (:func:`adverbs.skills.label_file.pair_sequence`,
found one by one with :func:`~adverbs.skills.label_file.pair_at`), and a session asks for the first pair of the sequence the file holds no answer for, so a
rerun, or another front end, goes on where the last one stopped.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Callable

import numpy as np

from adverbs.skills.core import TaskSpace
from adverbs.skills.file_kinds import check_output_kind
from adverbs.skills.journal import JournalError, JsonLinesJournal, now
from adverbs.skills.label_file import LabelAnswer, LabelFileError, pair_at, read_label_file

__all__ = ["LabelSession", "answered_pairs"]


def answered_pairs(answers: list[LabelAnswer], path: Path, seed: int) -> dict[int, bool]:
    """``{pair: labelled}`` for the answers of a file written by ``adverbs label`` with ``seed``.

    Raises
    ------
    LabelFileError
        An answer has no pair number (the file was not written by ``adverbs label``) or is of
        another seed.
    """
    answered: dict[int, bool] = {}
    for answer in answers:
        if answer.pair is None:
            raise LabelFileError(path, answer.line,
                                 "this line has no pair number and seed, so the file was not "
                                 "written by 'adverbs label' and cannot be resumed; choose "
                                 "another --out")
        if answer.seed != seed:
            raise LabelFileError(path, answer.line,
                                 f"the file holds pairs of seed {answer.seed}; rerun with --seed "
                                 f"{answer.seed} or choose another --out")
        answered[answer.pair] = answer.phrase is not None
    return answered


class LabelSession:
    """A label file, locked for this process, with the answers it holds.

    Use :meth:`open`; ``answered`` maps every pair answered to whether it got a phrase,
    ``labels`` counts the phrases, ``warnings`` lists the repairs made on opening (a cut-off
    last line dropped).
    """

    def __init__(self, journal: JsonLinesJournal, grammar, space: TaskSpace, seed: int,
                 answered: dict[int, bool], warnings: list[str]) -> None:
        self.journal = journal
        self.grammar = grammar
        self.space = space
        self.seed = seed
        self.answered = answered
        self.warnings = warnings
        self._cursor = 0  # no pair before it is unanswered

    @property
    def path(self) -> Path:
        return self.journal.path

    @property
    def labels(self) -> int:
        return sum(self.answered.values())

    @classmethod
    def open(cls, path: str | Path, grammar, space: TaskSpace, seed: int, wait: bool = False,
             waiting: Callable[[str], None] | None = None, hint: str = "") -> "LabelSession":
        """Lock ``path`` (creating it), repair a cut-off last line and read what it holds.

        ``wait`` blocks while another process writes the file (``waiting`` is told whom for);
        ``hint`` ends the message of the error raised otherwise.

        Raises
        ------
        adverbs.options.OutputPathError
            The file is not a label file (a model, a transcript, text).
        adverbs.skills.file_lock.FileLockedError
            Another process writes it and ``wait`` is false.
        LabelFileError
            A line is malformed, of other axes or another seed, or answers a pair twice.
        """
        path = Path(path)
        journal = JsonLinesJournal(path).lock(wait=wait, waiting=waiting, hint=hint)
        try:
            # Looked at under the lock, so nobody changes the file between look and write.
            check_output_kind(path, "--out", "a label file", {"labels", "cut"})
            try:
                entries, warnings = journal.recover()
            except JournalError as exc:
                raise LabelFileError(path, exc.line, exc.message, exc.column) from None
            answers = read_label_file(path, grammar, space, entries=entries)
            answered = answered_pairs(answers, path, seed)
        except BaseException:
            journal.close()
            raise
        return cls(journal, grammar, space, seed, answered, warnings)

    def close(self) -> None:
        """Release the lock (a file that was created and got no record is removed)."""
        self.journal.close()

    def __enter__(self) -> "LabelSession":
        return self

    def __exit__(self, *exc_info) -> None:
        self.close()

    def next_pair(self) -> tuple[int, np.ndarray, np.ndarray]:
        """``(index, τ, τ')`` of the first pair of the seed's sequence not answered yet."""
        while self._cursor in self.answered:
            self._cursor += 1
        return (self._cursor, *pair_at(self.space, self.seed, self._cursor))

    def _pair(self, index: int, tau, tau_prime, who: str) -> dict[str, Any]:
        if index in self.answered:
            raise ValueError(f"pair {index} is answered already in {self.path}")
        return {"pair": int(index), "seed": self.seed, "labeller": who, "labelled_at": now(),
                "tau": [float(v) for v in tau], "tau_prime": [float(v) for v in tau_prime]}

    def add_label(self, index: int, tau, tau_prime, phrase: str, who: str) -> None:
        """Append the phrase ``who`` gave for pair ``index`` (parsed first: a phrase the grammar
        rejects raises its :class:`~adverbs.AdverbError` and nothing is written)."""
        self.grammar.parse(phrase)
        common = self._pair(index, tau, tau_prime, who)
        tau, tau_prime = common.pop("tau"), common.pop("tau_prime")
        self.journal.append({
            "phrase": phrase, "tau": tau, "tau_prime": tau_prime,
            "delta": [b - a for a, b in zip(tau, tau_prime)],
            "grammar": self.grammar.name, "axes": list(self.grammar.axes), **common,
        })
        self.answered[int(index)] = True

    def add_same(self, index: int, tau, tau_prime, who: str) -> None:
        """Append that ``who`` saw no difference worth a word in pair ``index``."""
        record = {"kind": "same", "same": True, **self._pair(index, tau, tau_prime, who),
                  "grammar": self.grammar.name, "axes": list(self.grammar.axes)}
        self.journal.append(record, comment=True)
        self.answered[int(index)] = False

    def add_comment(self, kind: str, index: int | None, who: str, **fields: Any) -> None:
        """Append a comment record that decides nothing (``kind`` other than ``"same"``): a
        rejected attempt (``text``, ``error``), a remark."""
        if kind == "same":
            raise ValueError("a 'same' decision is recorded with add_same")
        record = {"kind": kind, "pair": index, "seed": self.seed, "labeller": who,
                  "at": now(), **fields}
        self.journal.append(record, comment=True)
