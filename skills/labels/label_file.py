"""Reading a label file: one definition of a line, a pair and a duplicate for every reader.

``adverbs fit``, ``adverbs experiment --labels``, ``adverbs agreement`` and the resume of
``adverbs label`` all read label files through :func:`read_label_file`, so a file one accepts
the others read alike. A label file is a journal (:mod:`adverbs.skills.storage.journal`: lines end
at a line feed only, records read within bounds), one labelled pair per line::

    {"phrase": "a little faster and much higher", "tau": [2.1, -3.0],
     "tau_prime": [1.7, 9.5], "delta": [-0.4, 12.5],
     "grammar": "ball-throw", "axes": ["speed", "height"],
     "pair": 12, "seed": 0, "labeller": "P01", "labelled_at": "2025-01-01T10:00:00+00:00"}

``phrase`` is the text the person wrote (parsed on reading, so labels written by hand drop in
unchanged), ``delta`` must equal ``tau_prime - tau``, ``axes`` must be the axes of the grammar
the file is read against, and τ and τ' must lie in the task space. ``pair`` and ``seed``
(written by ``adverbs label``, absent from hand-written files) say the pair is pair ``pair`` of
the seed's sequence (:func:`pair_sequence`); τ and τ' are checked against it
(:func:`pair_at` finds any pair at once, however large its number).

A comment ``# {"kind": "same", "same": true, "pair": 7, "seed": 0, "tau": ..., ...}`` records
that the person saw no difference worth a word in that pair. Four more kinds of comment say
something to a reader; any other comment (another ``kind``, a note in words) decides nothing:

- ``# {"kind": "repeat", "phrase": "higher" or null, "pair": 3, "seed": 0, "tau": ..., ...}``:
  a consistency check, pair 3 shown again after it was answered and answered again (``null``:
  called "same"). Its fields are checked as an answer's; it needs an answer of pair 3 before it,
  and a pair is repeated once. Repeats are not labels: :func:`read_label_file` leaves them out
  (``adverbs fit`` never trains on a pair twice); ``adverbs agreement`` compares them with the
  first answers, each person with themselves.
- ``# {"kind": "withdrawn", "withdraws": "answer" | "repeat", "pair": 3, "seed": 0, ...}``:
  the person took back (undid) the answer, or the repeat, of pair 3 standing before it. From
  there on that answer counts nowhere and the pair may be answered again; an answer whose repeat
  stands is withdrawn only after the repeat.
- ``# {"kind": "rejected", "phrase": "fastr", "error": {...}, "pair": 3, ...}``: an attempt the
  grammar refused, kept for the study and counted by :func:`read_label_records`.
- ``# {"kind": "study", "order": "shuffled", "labeller": "P01", ...}``: how the pairs were
  ordered for this person (:mod:`adverbs.skills.human.study`); at most one.

Every answer may carry ``seconds``, the time from showing the pair to the answer.

*One answer per pair.* A pair answered twice (the same pair number of the same seed, or the
same τ and τ') is refused at its second line, naming the first and saying whether the two
agree: duplicates would leak across cross-validation folds and count twice in training.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from adverbs.skills.core.protocols import TaskSpace
from adverbs.skills.labels.records import (
    REJECTED,
    REPEAT,
    STUDY,
    WITHDRAWN,
    LabelAnswer,
    LabelFileError,
    LabelledPair,
    LabelRecords,
)
from adverbs.skills.labels.seed_pairs import pair_at, pair_sequence
from adverbs.skills.storage.journal import Entry, JournalError, iter_journal

__all__ = [
    "LabelFileError",
    "LabelledPair",
    "LabelAnswer",
    "LabelRecords",
    "pair_sequence",
    "pair_at",
    "read_label_file",
    "read_label_records",
    "REPEAT",
    "WITHDRAWN",
    "REJECTED",
    "STUDY",
]


def _vector(value, name: str, path, lineno: int, dim: int | None) -> tuple[float, ...]:
    if not isinstance(value, list) or not all(
        isinstance(v, (int, float)) and not isinstance(v, bool) for v in value
    ):
        raise LabelFileError(path, lineno, f"{name!r} must be a list of numbers, got {value!r}")
    if dim is not None and len(value) != dim:
        raise LabelFileError(path, lineno, f"{name!r} must have {dim} entries, got {len(value)}")
    if not all(np.isfinite(value)):
        raise LabelFileError(path, lineno, f"{name!r} must be finite, got {value!r}")
    return tuple(float(v) for v in value)


def _whole(record: dict, name: str, path, lineno: int) -> int:
    value = record[name]
    if not isinstance(value, int) or isinstance(value, bool) or value < 0:
        raise LabelFileError(
            path, lineno, f"{name!r} must be a whole number of at least 0, got {value!r}"
        )
    return value


class _Reader:
    """Checks the entries of one label file in order, remembering the answers that stand."""

    def __init__(self, path: Path, grammar, task_space: TaskSpace | None) -> None:
        self.path, self.grammar, self.space = path, grammar, task_space
        self.axes = list(grammar.axes)
        self.dim = None if task_space is None else task_space.dim
        self.first: dict[tuple, LabelAnswer] = {}  # by pair number and by (τ, τ')
        self.repeats: dict[tuple[int, int], LabelAnswer] = {}  # by (seed, pair)
        self.standing: dict[int, LabelAnswer] = {}  # by line, in file order
        self.rejected: list[dict] = []
        self.study: dict | None = None
        self.withdrawn = 0

    def fail(self, entry: Entry, message: str, column: int | None = None):
        raise LabelFileError(self.path, entry.line, message, column)

    def read(self, entry: Entry) -> None:
        """Take one entry: an answer, or a comment of a kind that says something."""
        record = entry.record
        kind = record.get("kind") if entry.comment else None
        if not entry.comment:
            self._first(entry, self.answer(entry, record.get("phrase")))
        elif kind == REPEAT:
            self._repeat(entry)
        elif kind == WITHDRAWN:
            self._withdraw(entry)
        elif kind == STUDY:
            if self.study is not None:
                self.fail(
                    entry,
                    f"a second study record (the first is on line "
                    f"{self.study['line']}); a file has one order of pairs",
                )
            self.study = {**record, "line": entry.line}
        elif kind == REJECTED:
            self.rejected.append({**record, "line": entry.line})
        elif record.get("same") is True:
            self._first(entry, self.answer(entry, None))

    def answer(self, entry: Entry, phrase, repeat: bool = False) -> LabelAnswer:
        """The answer of a line (``phrase`` ``None`` for "same"), its fields checked."""
        record = entry.record
        if repeat:
            required = ("phrase", "tau", "tau_prime", "pair", "seed")
        else:
            required = ("phrase", "tau", "tau_prime", "axes") if not entry.comment else ()
        missing = [k for k in required if k not in record]
        if missing:
            self.fail(entry, f"missing field(s) {', '.join(missing)}")
        if "axes" in record and record["axes"] != self.axes:
            self.fail(
                entry,
                f"labelled for axes {record['axes']!r} (grammar "
                f"{record.get('grammar')!r}), not for the {self.grammar.name!r} "
                f"grammar's axes {self.axes!r}",
            )
        if (phrase is not None or not (entry.comment or repeat)) and not isinstance(phrase, str):
            self.fail(entry, f"'phrase' must be text, got {phrase!r}")
        tau = tau_prime = None
        if "tau" in record or "tau_prime" in record:
            tau = _vector(record.get("tau"), "tau", self.path, entry.line, self.dim)
            tau_prime = _vector(
                record.get("tau_prime"), "tau_prime", self.path, entry.line, len(tau)
            )
            self._check_step(entry, tau, tau_prime)
        if phrase is not None:
            self._check_phrase(entry, phrase)
        pair = seed = None
        if "pair" in record or "seed" in record:
            pair, seed = self._numbered(entry)
            self._check_drawn(entry, pair, seed, tau, tau_prime)
        labeller = record.get("labeller") if isinstance(record.get("labeller"), str) else None
        grammar = record.get("grammar") if isinstance(record.get("grammar"), str) else None
        seconds = record.get("seconds")
        seconds = (
            float(seconds)
            if isinstance(seconds, (int, float)) and not isinstance(seconds, bool)
            else None
        )
        return LabelAnswer(
            entry.line, phrase, tau, tau_prime, pair, seed, labeller, grammar, seconds, repeat
        )

    def _numbered(self, entry: Entry) -> tuple[int, int]:
        record = entry.record
        if "pair" not in record or "seed" not in record:
            self.fail(
                entry,
                "a line with a pair number needs its seed too, and one with a seed its pair number",
            )
        return (
            _whole(record, "pair", self.path, entry.line),
            _whole(record, "seed", self.path, entry.line),
        )

    def _check_step(self, entry: Entry, tau, tau_prime) -> None:
        record = entry.record
        if "delta" in record:
            delta = _vector(record["delta"], "delta", self.path, entry.line, len(tau))
            expected = [b - a for a, b in zip(tau, tau_prime)]
            if not np.allclose(delta, expected, rtol=1e-6, atol=1e-6):
                self.fail(entry, f"'delta' {list(delta)} is not tau_prime - tau {expected}")
        if self.space is not None:
            for name, value in (("tau", tau), ("tau_prime", tau_prime)):
                if not self.space.contains(value):
                    self.fail(entry, f"{name!r} {list(value)} lies outside the task space")

    def _check_phrase(self, entry: Entry, phrase: str) -> None:
        from adverbs import AdverbError

        try:
            self.grammar.parse(phrase)
        except AdverbError as exc:
            column = getattr(exc, "column", None)
            self.fail(
                entry,
                f"phrase {phrase!r}: {getattr(exc, 'message', exc)}"
                + (f" (column {column} of the phrase)" if column else ""),
            )

    def _check_drawn(self, entry: Entry, pair: int, seed: int, tau, tau_prime) -> None:
        if self.space is None or tau is None:
            return
        drawn = pair_at(self.space, seed, pair)
        if not all(
            np.allclose(np.asarray(v), d, rtol=0, atol=1e-9)
            for v, d in zip((tau, tau_prime), drawn)
        ):
            self.fail(
                entry,
                f"pair {pair} is not the pair seed {seed} draws for this task; the "
                f"file belongs to another task or was edited",
            )

    @staticmethod
    def _keys(answer: LabelAnswer) -> list[tuple]:
        keys = []
        if answer.pair is not None:
            keys.append(("pair", answer.seed, answer.pair))
        if answer.tau is not None:
            keys.append(("tau", answer.tau, answer.tau_prime))
        return keys

    def _first(self, entry: Entry, answer: LabelAnswer) -> None:
        """Take a pair's (first) answer, refusing a pair that has one standing."""
        keys = self._keys(answer)
        for key in keys:
            first = self.first.get(key)
            if first is not None:
                what = (
                    f"pair {answer.pair}"
                    if answer.pair is not None
                    else f"the pair tau {list(answer.tau)}, tau_prime {list(answer.tau_prime)}"
                )
                self.fail(
                    entry,
                    f"{what} is answered a second time (first on line {first.line})"
                    f": {_compared(first.phrase, answer.phrase)}",
                )
        for key in keys:
            self.first[key] = answer
        self.standing[answer.line] = answer

    def _repeat(self, entry: Entry) -> None:
        """Take a consistency check: a pair answered before, shown and answered again."""
        answer = self.answer(entry, entry.record.get("phrase"), repeat=True)
        if ("pair", answer.seed, answer.pair) not in self.first:
            self.fail(entry, f"a repeat of pair {answer.pair}, which has no answer before it")
        earlier = self.repeats.get((answer.seed, answer.pair))
        if earlier is not None:
            self.fail(
                entry,
                f"pair {answer.pair} is repeated a second time (first repeat on "
                f"line {earlier.line})",
            )
        self.repeats[(answer.seed, answer.pair)] = answer
        self.standing[answer.line] = answer

    def _withdraw(self, entry: Entry) -> None:
        """Take back the answer (or the repeat) of a pair: it no longer counts."""
        pair, seed = self._numbered(entry)
        what = entry.record.get("withdraws")
        if what not in ("answer", "repeat"):
            self.fail(entry, f"'withdraws' must be 'answer' or 'repeat', got {what!r}")
        repeat = self.repeats.get((seed, pair))
        if what == "repeat":
            if repeat is None:
                self.fail(entry, f"withdraws the repeat of pair {pair}, which has none standing")
            del self.repeats[(seed, pair)]
            target = repeat
        else:
            target = self.first.get(("pair", seed, pair))
            if target is None:
                self.fail(entry, f"withdraws the answer of pair {pair}, which has none standing")
            if repeat is not None:
                self.fail(
                    entry,
                    f"withdraws the answer of pair {pair} while its repeat on line "
                    f"{repeat.line} stands; withdraw the repeat first",
                )
            for key in self._keys(target):
                del self.first[key]
        del self.standing[target.line]
        self.withdrawn += 1

    def records(self) -> LabelRecords:
        standing = list(self.standing.values())
        return LabelRecords(
            tuple(a for a in standing if not a.repeat),
            tuple(a for a in standing if a.repeat),
            tuple(self.rejected),
            self.study,
            self.withdrawn,
        )


def _compared(first: str | None, second: str | None) -> str:
    def said(phrase):
        return "called 'same'" if phrase is None else repr(phrase)

    if first == second:
        return "the same answer again" if first is not None else "called 'same' both times"
    return f"{said(first)} there, {said(second)} here; which one holds?"


def read_label_file(
    path: str | Path,
    grammar,
    task_space: TaskSpace | None = None,
    entries: list[Entry] | None = None,
) -> list[LabelAnswer]:
    """Every standing answer of a label file, one per pair, each line checked (see the module
    docstring); repeats and withdrawn answers are left out.

    Parameters
    ----------
    entries : list of Entry, optional
        The file's entries when the caller has read them already (``adverbs label`` reads and
        repairs the file under its lock); by default the file is read without changing it.

    Raises
    ------
    LabelFileError
        Naming the file and line: a line that is not a JSON object or lies beyond the
        reader's bounds, a record that is malformed, of other axes, outside the task space,
        not the pair its seed draws, or answering a pair answered before, a phrase the
        grammar rejects, a repeat or withdrawal of nothing, a last line cut off.
    """
    return list(read_label_records(path, grammar, task_space, entries).answers)


def read_label_records(
    path: str | Path,
    grammar,
    task_space: TaskSpace | None = None,
    entries: list[Entry] | None = None,
) -> LabelRecords:
    """Everything a label file says (:class:`LabelRecords`), checked as
    :func:`read_label_file` checks it."""
    path = Path(path)
    reader = _Reader(path, grammar, task_space)
    source = iter_journal(path) if entries is None else iter(entries)
    try:
        for entry in source:
            reader.read(entry)
    except OSError as exc:
        raise LabelFileError(path, None, f"cannot read the label file ({exc.strerror})") from None
    except JournalError as exc:
        raise LabelFileError(path, exc.line, exc.message, exc.column) from None
    return reader.records()
