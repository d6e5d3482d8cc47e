"""Reading a label file: one definition of a line, a pair and a duplicate for every reader.

``adverbs fit``, ``adverbs experiment --labels``, ``adverbs agreement`` and the resume of
``adverbs label`` all read label files through :func:`read_label_file`, so a file one accepts
the others read alike. A label file is a journal (:mod:`adverbs.skills.journal`: lines end at a
line feed only, records read within bounds), one labelled pair per line::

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
that the person saw no difference worth a word in that pair; any other comment (another
``kind``, a note in words) decides nothing.

*One answer per pair.* A pair answered twice (the same pair number of the same seed, or the
same τ and τ') is refused at its second line, naming the first and saying whether the two
agree: duplicates would leak across cross-validation folds and count twice in training.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Iterator

import numpy as np

from adverbs.skills.core import TaskSpace
from adverbs.skills.errors import SkillError
from adverbs.skills.journal import Entry, JournalError, iter_journal

__all__ = ["LabelFileError", "LabelledPair", "LabelAnswer", "pair_sequence", "pair_at",
           "read_label_file"]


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
    ``tau_prime`` are ``None`` only for a "same" line of an old file that did not record them.
    """

    line: int
    phrase: str | None
    tau: tuple[float, ...] | None
    tau_prime: tuple[float, ...] | None
    pair: int | None = None
    seed: int | None = None
    labeller: str | None = None
    grammar: str | None = None

    @property
    def labelled(self) -> LabelledPair | None:
        return None if self.phrase is None else LabelledPair(self.phrase, self.tau, self.tau_prime)


def pair_sequence(space: TaskSpace, seed: int) -> Iterator[tuple[int, np.ndarray, np.ndarray]]:
    """``(i, τ, τ')`` for i = 0, 1, ...: the pairs of ``seed``, the same on every call.

    Pair ``i`` is the ``i``-th draw of two task parameters uniformly from the task space with
    ``numpy.random.default_rng(seed)``.
    """
    rng = np.random.default_rng(seed)
    index = 0
    while True:
        tau = space.sample(rng)
        tau_prime = space.sample(rng)
        yield index, tau, tau_prime
        index += 1


def pair_at(space: TaskSpace, seed: int, index: int) -> tuple[np.ndarray, np.ndarray]:
    """Pair ``index`` of :func:`pair_sequence`, found without drawing the pairs before it.

    Each coordinate of a uniform draw takes one 64-bit output of the generator (PCG64, numpy's
    default), so pair ``index`` starts ``2 · dim · index`` outputs in, and the generator jumps
    there (``advance``, logarithmic in the distance).
    """
    rng = np.random.default_rng(seed)
    rng.bit_generator.advance(2 * space.dim * index)
    return space.sample(rng), space.sample(rng)


def _vector(value, name: str, path, lineno: int, dim: int | None) -> tuple[float, ...]:
    if not isinstance(value, list) or not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value):
        raise LabelFileError(path, lineno, f"{name!r} must be a list of numbers, got {value!r}")
    if dim is not None and len(value) != dim:
        raise LabelFileError(path, lineno, f"{name!r} must have {dim} entries, got {len(value)}")
    if not all(np.isfinite(value)):
        raise LabelFileError(path, lineno, f"{name!r} must be finite, got {value!r}")
    return tuple(float(v) for v in value)


def _whole(record: dict, name: str, path, lineno: int) -> int:
    value = record[name]
    if not isinstance(value, int) or isinstance(value, bool) or value < 0:
        raise LabelFileError(path, lineno, f"{name!r} must be a whole number of at least 0, got "
                                           f"{value!r}")
    return value


class _Reader:
    """Checks the entries of one label file in order, remembering the pairs answered."""

    def __init__(self, path: Path, grammar, task_space: TaskSpace | None) -> None:
        self.path, self.grammar, self.space = path, grammar, task_space
        self.axes = list(grammar.axes)
        self.dim = None if task_space is None else task_space.dim
        self.first: dict[tuple, LabelAnswer] = {}

    def fail(self, entry: Entry, message: str, column: int | None = None):
        raise LabelFileError(self.path, entry.line, message, column)

    def answer(self, entry: Entry) -> LabelAnswer:
        record = entry.record
        same = entry.comment
        required = () if same else ("phrase", "tau", "tau_prime", "axes")
        missing = [k for k in required if k not in record]
        if missing:
            self.fail(entry, f"missing field(s) {', '.join(missing)}")
        if "axes" in record and record["axes"] != self.axes:
            self.fail(entry, f"labelled for axes {record['axes']!r} (grammar "
                             f"{record.get('grammar')!r}), not for the {self.grammar.name!r} "
                             f"grammar's axes {self.axes!r}")
        phrase = None if same else record["phrase"]
        if not same and not isinstance(phrase, str):
            self.fail(entry, f"'phrase' must be text, got {phrase!r}")
        tau = tau_prime = None
        if "tau" in record or "tau_prime" in record:
            tau = _vector(record.get("tau"), "tau", self.path, entry.line, self.dim)
            tau_prime = _vector(record.get("tau_prime"), "tau_prime", self.path, entry.line,
                                len(tau))
            self._check_step(entry, tau, tau_prime)
        if phrase is not None:
            self._check_phrase(entry, phrase)
        pair = seed = None
        if "pair" in record or "seed" in record:
            if "pair" not in record or "seed" not in record:
                self.fail(entry, "a line with a pair number needs its seed too, and one with a "
                                 "seed its pair number")
            pair = _whole(record, "pair", self.path, entry.line)
            seed = _whole(record, "seed", self.path, entry.line)
            self._check_drawn(entry, pair, seed, tau, tau_prime)
        labeller = record.get("labeller") if isinstance(record.get("labeller"), str) else None
        grammar = record.get("grammar") if isinstance(record.get("grammar"), str) else None
        answer = LabelAnswer(entry.line, phrase, tau, tau_prime, pair, seed, labeller, grammar)
        self._check_once(entry, answer)
        return answer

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
            self.fail(entry, f"phrase {phrase!r}: {getattr(exc, 'message', exc)}"
                             + (f" (column {column} of the phrase)" if column else ""))

    def _check_drawn(self, entry: Entry, pair: int, seed: int, tau, tau_prime) -> None:
        if self.space is None or tau is None:
            return
        drawn = pair_at(self.space, seed, pair)
        if not all(np.allclose(np.asarray(v), d, rtol=0, atol=1e-9)
                   for v, d in zip((tau, tau_prime), drawn)):
            self.fail(entry, f"pair {pair} is not the pair seed {seed} draws for this task; the "
                             f"file belongs to another task or was edited")

    def _check_once(self, entry: Entry, answer: LabelAnswer) -> None:
        keys = []
        if answer.pair is not None:
            keys.append(("pair", answer.seed, answer.pair))
        if answer.tau is not None:
            keys.append(("tau", answer.tau, answer.tau_prime))
        for key in keys:
            first = self.first.get(key)
            if first is not None:
                what = (f"pair {answer.pair}" if answer.pair is not None else
                        f"the pair tau {list(answer.tau)}, tau_prime {list(answer.tau_prime)}")
                self.fail(entry, f"{what} is answered a second time (first on line {first.line})"
                                 f": {_compared(first.phrase, answer.phrase)}")
        for key in keys:
            self.first[key] = answer


def _compared(first: str | None, second: str | None) -> str:
    def said(phrase):
        return "called 'same'" if phrase is None else repr(phrase)

    if first == second:
        return "the same answer again" if first is not None else "called 'same' both times"
    return f"{said(first)} there, {said(second)} here; which one holds?"


def read_label_file(path: str | Path, grammar, task_space: TaskSpace | None = None,
                    entries: list[Entry] | None = None) -> list[LabelAnswer]:
    """Every answer of a label file, each line checked (see the module docstring).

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
        grammar rejects, a last line cut off.
    """
    path = Path(path)
    reader = _Reader(path, grammar, task_space)
    source = iter_journal(path) if entries is None else iter(entries)
    answers = []
    try:
        for entry in source:
            if not entry.comment or entry.record.get("same") is True:
                answers.append(reader.answer(entry))
    except OSError as exc:
        raise LabelFileError(path, None, f"cannot read the label file ({exc.strerror})") from None
    except JournalError as exc:
        raise LabelFileError(path, exc.line, exc.message, exc.column) from None
    return answers
