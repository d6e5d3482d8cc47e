"""A label file open for labelling: locked, repaired, checked, and appended to one answer at a time.

``adverbs label`` collects answers through :class:`LabelSession`, and so does its web page
(:mod:`adverbs.skills.human.web`): the session holds the file's exclusive lock from
:meth:`LabelSession.open` to :meth:`LabelSession.close`, so a second writer is refused naming
the first (or waits), and every method that changes the file appends its record (before the
file's first one, the study record) and returns once it is on disk (a rejected attempt
within a second).

Records (see :mod:`adverbs.skills.labels.label_file` for the fields a reader checks)::

    # {"kind": "study", "order": "shuffled", "labeller": "P01", "seed": 0, "block": 30,
       "repeat_every": 10, "at": "..."}
    {"phrase": "much higher", "tau": [...], "tau_prime": [...], "delta": [...],
     "grammar": "ball-throw", "axes": ["speed", "height"],
     "pair": 3, "seed": 0, "labeller": "P01", "labelled_at": "...", "seconds": 6.2}
    # {"kind": "same", "same": true, "pair": 4, ..., "seconds": 2.5}
    # {"kind": "rejected", "phrase": "fastr", "error": {"kind": "UnknownWordError",
       "message": "...", "column": 1}, "pair": 5, "seed": 0, "labeller": "P01", "at": "...",
       "seconds": 3.1}
    # {"kind": "repeat", "phrase": "higher", "pair": 3, ..., "seconds": 4.0}
    # {"kind": "withdrawn", "withdraws": "answer", "phrase": "much higher", "pair": 3, ...}

*Which pairs.* :meth:`LabelSession.show` puts the next pair before the person: a repeat when
one is due, else the first pair of the participant's order
(:class:`~adverbs.skills.human.study.StudyPlan`) the file holds no answer for, so a rerun, or
another front end, goes on where the last one stopped. ``seconds`` is the time from
:meth:`~LabelSession.show` to the answer. :meth:`~LabelSession.undo` withdraws the last answer
standing (a withdrawal record; the reader then counts the answer nowhere), and that pair is
shown next again.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from adverbs.skills.core.protocols import TaskSpace
from adverbs.skills.human.answers import error_record
from adverbs.skills.human.resume import answered_pairs, resumed_plan
from adverbs.skills.human.study import StudyPlan
from adverbs.skills.labels.label_file import (
    REJECTED,
    REPEAT,
    WITHDRAWN,
    LabelFileError,
    LabelRecords,
    pair_at,
    read_label_records,
)
from adverbs.skills.storage.file_kinds import check_output_kind
from adverbs.skills.storage.journal import JournalError, JsonLinesJournal, now

__all__ = ["LabelSession", "Shown", "answered_pairs"]


@dataclass(frozen=True)
class Shown:
    """A pair put before the person: pair number ``index``, its τ and τ', whether it is a
    consistency check (``repeat``), and when it was shown (``time.monotonic``)."""

    index: int
    tau: np.ndarray
    tau_prime: np.ndarray
    repeat: bool
    shown_at: float

    def seconds(self) -> float:
        """Seconds since the pair was shown."""
        return round(time.monotonic() - self.shown_at, 3)

    def restarted(self) -> Shown:
        """The same pair, its clock started now (once its pictures are in front of the
        person)."""
        return replace(self, shown_at=time.monotonic())


class LabelSession:
    """A label file, locked for this process, with the answers it holds.

    Use :meth:`open`. ``answered`` maps every pair answered to whether it got a phrase,
    ``repeated`` every pair repeated to the same, ``labels`` counts the phrases, ``plan`` is the
    participant's order, ``warnings`` lists the repairs made on opening (a cut-off last line
    dropped).
    """

    def __init__(
        self,
        journal: JsonLinesJournal,
        grammar,
        space: TaskSpace,
        seed: int,
        records: LabelRecords,
        plan: StudyPlan,
        warnings: list[str],
    ) -> None:
        self.journal, self.grammar, self.space, self.seed = journal, grammar, space, seed
        self.plan, self.who, self.warnings = plan, plan.labeller, warnings
        self.answered = answered_pairs(list(records.answers), journal.path, seed)
        self.repeated = {a.pair: a.phrase is not None for a in records.repeats}
        # The answers standing, in the order given: (pair, repeat, phrase); the last is undone.
        self.history = [(a.pair, a.repeat, a.phrase) for a in records.history]
        self.rejected = len(records.rejected)
        self._begun = records.study is not None or plan.plain
        self._position = 0  # no position of the order before it holds an unanswered pair
        # The time each record is stamped with: now, or (an export from a store) the time the
        # answer was given.
        self.clock: Callable[[], str] = now

    @property
    def path(self) -> Path:
        return self.journal.path

    @property
    def labels(self) -> int:
        return sum(self.answered.values())

    @classmethod
    def open(
        cls,
        path: str | Path,
        grammar,
        space: TaskSpace,
        seed: int,
        who: str = "person",
        order: str | None = None,
        repeat_every: int | None = None,
        block: int = 1,
        defaults: tuple[str, int] = ("seed", 0),
        wait: bool = False,
        waiting: Callable[[str], None] | None = None,
        hint: str = "",
    ) -> LabelSession:
        """Lock ``path`` (creating it), repair a cut-off last line and read what it holds.

        ``order``, ``repeat_every`` and ``block`` set the plan of a new file (``None``: the
        ``defaults`` order and repeats, by default the seed's order and none); a file begun
        already keeps its own, and naming another is refused. ``wait`` blocks while another process
        writes the file (``waiting`` is told whom for); ``hint`` ends the message of the error
        raised otherwise.

        Raises
        ------
        adverbs.io.paths.OutputPathError
            The file is not a label file (a model, a transcript, text).
        adverbs.skills.storage.file_lock.FileLockedError
            Another process writes it and ``wait`` is false.
        LabelFileError
            A line is malformed, of other axes or another seed, answers a pair twice, or the
            file's plan is another's or other than the options say.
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
            records = read_label_records(path, grammar, space, entries=entries)
            plan = resumed_plan(records, path, seed, who, order, repeat_every, block, defaults)
            session = cls(journal, grammar, space, seed, records, plan, warnings)
        except BaseException:
            journal.close()
            raise
        return session

    def close(self) -> None:
        """Release the lock (a file that was created and got no record is removed)."""
        self.journal.close()

    def __enter__(self) -> LabelSession:
        return self

    def __exit__(self, *exc_info) -> None:
        self.close()

    # What to show ---------------------------------------------------------------------------

    def _repeat_due(self) -> int | None:
        if self.plan.repeats_due(self.labels) <= len(self.repeated):
            return None
        labelled = [
            pair for pair, repeat, phrase in self.history if not repeat and phrase is not None
        ]
        return self.plan.choose_repeat(labelled, set(self.repeated))

    def done(self, n: int) -> bool:
        """Whether the file holds ``n`` labels and every repeat they call for."""
        return self.labels >= n and self._repeat_due() is None

    def next_pair(self) -> tuple[int, np.ndarray, np.ndarray]:
        """``(index, τ, τ')`` of the first pair of the participant's order not answered yet."""
        while self.plan.pair_at_position(self._position) in self.answered:
            self._position += 1
        index = self.plan.pair_at_position(self._position)
        return (index, *pair_at(self.space, self.seed, index))

    def show(self) -> Shown:
        """The pair to put before the person now: a repeat when one is due, else the next
        pair of the order; its clock starts here."""
        repeat = self._repeat_due()
        if repeat is not None:
            index, tau, tau_prime = repeat, *pair_at(self.space, self.seed, repeat)
        else:
            index, tau, tau_prime = self.next_pair()
        return Shown(index, tau, tau_prime, repeat is not None, time.monotonic())

    # Writing ----------------------------------------------------------------------------------

    def _append(self, record: dict[str, Any], comment: bool = False, sync: bool = True) -> None:
        if not self._begun:
            self.journal.append({**self.plan.record(), "at": self.clock()}, comment=True)
            self._begun = True
        self.journal.append(record, comment=comment, sync=sync)

    def _pair(self, index: int, tau, tau_prime, who: str | None) -> dict[str, Any]:
        return {
            "pair": int(index),
            "seed": self.seed,
            "labeller": who or self.who,
            "labelled_at": self.clock(),
            "tau": [float(v) for v in tau],
            "tau_prime": [float(v) for v in tau_prime],
        }

    def _unanswered(self, index: int) -> None:
        if index in self.answered:
            raise ValueError(f"pair {index} is answered already in {self.path}")

    def _timed(self, seconds: float | None) -> dict[str, Any]:
        return {} if seconds is None else {"seconds": seconds}

    def add_label(
        self,
        index: int,
        tau,
        tau_prime,
        phrase: str,
        who: str | None = None,
        seconds: float | None = None,
    ) -> None:
        """Append the phrase ``who`` gave for pair ``index`` (parsed first: a phrase the grammar
        rejects raises its :class:`~adverbs.AdverbError` and nothing is written)."""
        self.grammar.parse(phrase)
        self._unanswered(index)
        common = self._pair(index, tau, tau_prime, who)
        tau, tau_prime = common.pop("tau"), common.pop("tau_prime")
        self._append(
            {
                "phrase": phrase,
                "tau": tau,
                "tau_prime": tau_prime,
                "delta": [b - a for a, b in zip(tau, tau_prime)],
                "grammar": self.grammar.name,
                "axes": list(self.grammar.axes),
                **common,
                **self._timed(seconds),
            }
        )
        self.answered[int(index)] = True
        self.history.append((int(index), False, phrase))

    def add_same(
        self, index: int, tau, tau_prime, who: str | None = None, seconds: float | None = None
    ) -> None:
        """Append that ``who`` saw no difference worth a word in pair ``index``."""
        self._unanswered(index)
        self._append(
            {
                "kind": "same",
                "same": True,
                **self._pair(index, tau, tau_prime, who),
                "grammar": self.grammar.name,
                "axes": list(self.grammar.axes),
                **self._timed(seconds),
            },
            comment=True,
        )
        self.answered[int(index)] = False
        self.history.append((int(index), False, None))

    def add_repeat(
        self, index: int, phrase: str | None, who: str | None = None, seconds: float | None = None
    ) -> None:
        """Append the answer to a consistency check of pair ``index`` (``None``: "same")."""
        if phrase is not None:
            self.grammar.parse(phrase)
        if index not in self.answered or index in self.repeated:
            raise ValueError(f"pair {index} has no answer to repeat, or is repeated already")
        self._append(
            {
                "kind": REPEAT,
                "phrase": phrase,
                **self._pair(index, *pair_at(self.space, self.seed, index), who),
                "grammar": self.grammar.name,
                "axes": list(self.grammar.axes),
                **self._timed(seconds),
            },
            comment=True,
        )
        self.repeated[int(index)] = phrase is not None
        self.history.append((int(index), True, phrase))

    def answer(self, shown: Shown, phrase: str | None) -> None:
        """Record the person's answer to ``shown``: a phrase, or ``None`` for "same"."""
        seconds = shown.seconds()
        if shown.repeat:
            self.add_repeat(shown.index, phrase, seconds=seconds)
        elif phrase is None:
            self.add_same(shown.index, shown.tau, shown.tau_prime, seconds=seconds)
        else:
            self.add_label(shown.index, shown.tau, shown.tau_prime, phrase, seconds=seconds)

    def reject(self, shown: Shown, text: str, error) -> None:
        """Record an attempt at ``shown`` that the grammar refused (``error``: its
        :class:`~adverbs.AdverbError`, or an error record already made)."""
        record = error if isinstance(error, dict) else error_record(error)
        self.add_comment(
            REJECTED,
            shown.index,
            None,
            phrase=text,
            error=record,
            repeat=shown.repeat,
            seconds=shown.seconds(),
        )
        self.rejected += 1

    def undo(self) -> tuple[int, bool, str | None] | None:
        """Withdraw the last answer standing; return it as ``(pair, repeat, phrase)``, or
        ``None`` when there is none. The pair is the next shown again."""
        if not self.history:
            return None
        index, repeat, phrase = self.history[-1]
        self._append(
            {
                "kind": WITHDRAWN,
                "withdraws": "repeat" if repeat else "answer",
                "phrase": phrase,
                "pair": index,
                "seed": self.seed,
                "labeller": self.who,
                "at": self.clock(),
            },
            comment=True,
        )
        self.history.pop()
        if repeat:
            del self.repeated[index]
        else:
            del self.answered[index]
        self._position = 0
        return index, repeat, phrase

    def add_comment(
        self,
        kind: str,
        index: int | None,
        who: str | None = None,
        sync: bool = False,
        **fields: Any,
    ) -> None:
        """Append a comment record that decides nothing (a rejected attempt, a remark): not of
        a kind a reader acts on (``same``, ``repeat``, ``withdrawn``, ``study``). It reaches
        the disk with the next answer, or within a second (``sync`` forces it at once)."""
        if kind in ("same", REPEAT, WITHDRAWN, "study"):
            raise ValueError(f"a {kind!r} record is written by its own method")
        self._append(
            {
                "kind": kind,
                **fields,
                "pair": index,
                "seed": self.seed,
                "labeller": who or self.who,
                "at": self.clock(),
            },
            comment=True,
            sync=sync,
        )
