"""Collecting labelled pairs from a person (Spiegel & Konidaris 2022, §3, with people in it).

The pairs come from the seed alone: pair ``i`` is the ``i``-th draw of two task parameters
``(τ, τ')`` uniformly from the task space with ``numpy.random.default_rng(seed)``, so every
person and every rerun with the same seed sees the same pairs in the same order. Both are
executed, the person sees the two outcomes side by side and says how the second differs from
the first.

The label file is the JSON Lines format of :mod:`adverbs.skills.labels` (``phrase``, ``tau``,
``tau_prime``, ``delta``, ``grammar``, ``axes``) with four more fields its reader ignores:
``pair`` (the index above), ``seed``, ``labeller`` (who gave it) and ``labelled_at``. Each label
is appended and fsynced the moment it is given, so Ctrl-C or the end of input loses nothing.

*No difference.* An empty line or ``same`` means the person sees no difference worth a word:
like the simulated labeller's ``None``, the pair gets no phrase and the next pair of the
sequence takes its place, so N labels are N phrases. The decision is kept in the file as a
comment line (``# {"pair": 7, "same": true, ...}``), which label readers skip, so a rerun does
not ask about that pair again. Any other comment line (a note a person adds, such as
``# {"pair": 40, "note": "skip this one"}``) is kept and decides nothing.

*Resuming.* A rerun with the same file reads it, drops a partially written last line (with a
warning), checks that the file was labelled for the same grammar and seed, and goes on with the
first pair of the sequence it holds no answer for, until N labels are there.
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import IO, Iterator

import numpy as np

from adverbs.console import LineReader
from adverbs.skills.core import Task, TaskSpace
from adverbs.skills.human.answers import explain, interpret
from adverbs.skills.journal import Entry, JsonLinesJournal
from adverbs.skills.human.pictures import Pictures
from adverbs.skills.human.teach import now
from adverbs.skills.labels import LabelFileError

QUESTION = "How does the SECOND execution differ from the FIRST?"


def pair_sequence(space: TaskSpace, seed: int) -> Iterator[tuple[int, np.ndarray, np.ndarray]]:
    """``(i, τ, τ')`` for i = 0, 1, ...: the pairs of ``seed``, the same on every call."""
    rng = np.random.default_rng(seed)
    index = 0
    while True:
        tau = space.sample(rng)
        tau_prime = space.sample(rng)
        yield index, tau, tau_prime
        index += 1


def _labels(count: int) -> str:
    return f"{count} label{'' if count == 1 else 's'}"


def _same_pair(recorded, drawn: np.ndarray) -> bool:
    if not isinstance(recorded, list) or len(recorded) != len(drawn):
        return False
    try:
        return bool(np.allclose(np.asarray(recorded, dtype=float), drawn, rtol=0, atol=1e-9))
    except (TypeError, ValueError):
        return False


def answered_pairs(entries: list[Entry], path: Path, grammar, seed: int, space: TaskSpace
                   ) -> tuple[dict[int, bool], int]:
    """The pairs a label file already answers, as ``{index: labelled}``, and its label count.

    Raises
    ------
    LabelFileError
        A line is labelled for other axes, another seed or another sequence of pairs, or is
        not a label this command wrote.
    """
    answered: dict[int, bool] = {}
    decisions: list[Entry] = []
    labels = 0
    axes = list(grammar.axes)
    for entry in entries:
        record = entry.record
        if entry.comment and record.get("same") is not True:
            # A note a person added, even one naming a pair, is no decision about that pair.
            continue
        if "axes" in record and record["axes"] != axes:
            raise LabelFileError(
                path, entry.line,
                f"labelled for axes {record['axes']!r} (grammar {record.get('grammar')!r}), not for "
                f"the {grammar.name!r} grammar's axes {axes!r}; choose another --out",
            )
        if "pair" not in record or "seed" not in record:
            raise LabelFileError(
                path, entry.line,
                "this line has no pair number and seed, so the file was not written by "
                "'adverbs label' and cannot be resumed; choose another --out",
            )
        if not isinstance(record["pair"], int) or isinstance(record["pair"], bool) \
                or record["pair"] < 0:
            raise LabelFileError(path, entry.line,
                                 f"'pair' must be a pair number, got {record['pair']!r}")
        if record["seed"] != seed:
            raise LabelFileError(
                path, entry.line,
                f"the file holds pairs of seed {record['seed']}; rerun with --seed {record['seed']} "
                f"or choose another --out",
            )
        answered[record["pair"]] = not entry.comment
        labels += 0 if entry.comment else 1
        decisions.append(entry)
    if answered:
        drawn_pairs = {}
        for index, tau, tau_prime in pair_sequence(space, seed):
            if index > max(answered):
                break
            drawn_pairs[index] = (tau, tau_prime)
        for entry in decisions:
            record = entry.record
            drawn = drawn_pairs[record["pair"]]
            if not (_same_pair(record.get("tau"), drawn[0])
                    and _same_pair(record.get("tau_prime"), drawn[1])):
                raise LabelFileError(
                    path, entry.line,
                    f"pair {record['pair']} is not the pair seed {seed} draws for this task; "
                    f"the file belongs to another task or was edited",
                )
    return answered, labels


def label(
    task: Task,
    grammar,
    n: int,
    path: str | Path,
    seed: int,
    reader: LineReader | None,
    labeller=None,
    who: str = "person",
    pictures: bool = True,
    picture_folder: str | Path | None = None,
    stdout: IO[str] | None = None,
    stderr: IO[str] | None = None,
) -> tuple[str, int]:
    """Collect labels until ``path`` holds ``n`` of them, or the person stops.

    Parameters
    ----------
    labeller : Labeller, optional
        A simulated person answering in place of ``reader`` (its ``None`` means "same").
    who : str
        Recorded in each label's ``labeller`` field.

    Returns
    -------
    status : str
        ``"complete"``, ``"quit"``, ``"end of input"`` or ``"interrupted"``.
    labels : int
        How many labels the file holds now.
    """
    stdout = stdout if stdout is not None else sys.stdout
    stderr = stderr if stderr is not None else sys.stderr
    path = Path(path)
    space = task.task_space
    journal = JsonLinesJournal(path)
    entries, warnings = journal.recover()
    for warning in warnings:
        print(f"warning: {warning}", file=stderr)
    answered, labels = answered_pairs(entries, path, grammar, seed, space)

    def say(text: str = "") -> None:
        print(text, file=stdout, flush=True)

    if labels >= n:
        say(f"{path} already holds {_labels(labels)} (asked for {n}).")
        return "complete", labels
    if answered:
        say(f"resuming {path}: {labels} of {_labels(n)} there, {len(answered) - labels} pair(s) "
            f"seen as the same.")
    folder = Path(picture_folder) if picture_folder else path.with_name(path.stem + "-pictures")
    drawer = Pictures(task.name, space, folder, enabled=pictures, stderr=stderr)
    skill = task.make_skill()
    if labeller is None:
        say(f"{QUESTION} Answer with a phrase; an empty line or 'same' if you see no "
            f"difference; 'quit' to stop (a rerun goes on where you stopped).")
    status = "complete"
    try:
        for index, tau, tau_prime in pair_sequence(space, seed):
            if labels >= n:
                break
            if index in answered:
                continue
            first, second = skill.execute(tau), skill.execute(tau_prime)
            base = {"tau": [float(v) for v in tau], "tau_prime": [float(v) for v in tau_prime]}
            if labeller is not None:
                phrase = labeller.describe(first.result, second.result)
                if phrase is not None:
                    grammar.parse(phrase)
            else:
                picture = drawer.pair(first, second, f"pair-{index:03d}",
                                      title=f"pair {index}: {QUESTION}")
                say(f"pair {index} (label {labels + 1} of {n}):")
                say(f"  first:  {drawer.describe(first)}")
                say(f"  second: {drawer.describe(second)}")
                if picture is not None:
                    say(f"  picture: {picture}")
                stop, phrase = _ask(grammar, reader, say)
                if stop:
                    status = stop
                    break
            common = {"pair": index, "seed": seed, "labeller": who, "labelled_at": now()}
            if phrase is None:
                journal.append({**common, "same": True, **base, "grammar": grammar.name,
                                "axes": list(grammar.axes)}, comment=True)
                answered[index] = False
                continue
            journal.append({
                "phrase": phrase, **base,
                "delta": [float(b - a) for a, b in zip(tau, tau_prime)],
                "grammar": grammar.name, "axes": list(grammar.axes), **common,
            })
            answered[index] = True
            labels += 1
    except KeyboardInterrupt:
        status = "interrupted"
        say()
    if status == "complete":
        say(f"{path} holds {_labels(labels)}.")
    else:
        say(f"stopped ({status}): {path} holds {labels} of {_labels(n)}; run the same command "
            f"again to go on.")
    return status, labels


def _ask(grammar, reader: LineReader, say) -> tuple[str | None, str | None]:
    """``(None, phrase)`` for a phrase the grammar accepts, ``(None, None)`` for "same", or
    ``(why, None)`` when the person stops (``"quit"`` or ``"end of input"``)."""
    while True:
        text = reader.read("second vs first> ")
        if text is None:
            return "end of input", None
        answer = interpret(text, grammar)
        if answer.kind == "quit":
            return "quit", None
        if answer.kind == "same":
            return None, None
        if answer.kind == "help":
            say(f"{QUESTION} A phrase such as 'a little higher', an empty line or 'same' for "
                f"no difference, 'quit' to stop.")
            continue
        if answer.kind == "good":
            say("  'good' ends a teaching session; here say how the second differs, or 'same'.")
            continue
        if answer.kind == "rejected":
            say(explain(text, answer.error))
            continue
        return None, text.strip()
