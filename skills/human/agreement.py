"""How far people's labels agree, pair by pair: the files of ``adverbs label`` joined on ``pair``.

Files labelled with the same task and seed hold answers about the same pairs ``(τ, τ')`` (pair
``i`` is the ``i``-th draw of the seed, :func:`adverbs.skills.labels.label_file.pair_sequence`). For
each file and a reference (the simulated person, say), the pairs both answered are split into those
both gave a phrase for and those one side or both called "same" (the ``{"kind": "same"}``
records). Every phrase is parsed through the task's grammar; on each axis a phrase has a *signed
level*, its normalised value times 3 (Spiegel & Konidaris 2022, §3: "a little" 1, a bare adverb 2,
"much" 3; minus for the negative pole word, 0 for an axis the phrase does not mention), and per axis
the two sides agree

* in sign when both levels are positive, both negative or both 0;
* exactly when the levels are equal, within one when they differ by at most 1;
* beyond chance by Cohen's kappa, the signed levels taken as categories.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field
from fractions import Fraction
from pathlib import Path

import numpy as np

from adverbs.skills.core.protocols import Task
from adverbs.skills.human.agreement_formats import agreement_csv, format_agreement
from adverbs.skills.labels.label_file import LabelFileError, read_label_records

__all__ = [
    "PairAnswers",
    "read_pair_answers",
    "signed_levels",
    "compare_answers",
    "self_agreement",
    "agreement_report",
    "format_agreement",
    "agreement_csv",
]


@dataclass(frozen=True)
class PairAnswers:
    """One label file by pair number: ``phrases[i]`` for a labelled pair, ``same`` for the
    pairs called "same", ``levels[i]`` the signed level per axis of ``phrases[i]``;
    ``repeats[i]`` the answer to pair ``i`` shown again (``None``: "same")."""

    path: str
    labeller: str | None
    seed: int
    phrases: dict[int, str]
    levels: dict[int, tuple[Fraction, ...]]
    same: frozenset[int]
    repeats: dict[int, str | None] = field(default_factory=dict)
    level_of: dict[str, tuple[Fraction, ...]] = field(default_factory=dict)

    @property
    def answered(self) -> frozenset[int]:
        return frozenset(self.phrases) | self.same


def signed_levels(reading) -> tuple[Fraction, ...]:
    """The signed level of each axis of ``reading``: ``3 · normalized``, in [-3, 3]."""
    return tuple(3 * value for value in reading.normalized)


def read_pair_answers(
    path: str | Path, task: Task, grammar, seed: int | None = None, reference: str | None = None
) -> PairAnswers:
    """Read a label file written by ``adverbs label`` for ``task``, without changing it.

    Every line is checked as :func:`adverbs.skills.labels.label_file.read_label_file` checks it for
    ``adverbs fit`` (so a pair answered twice is refused alike); here every answer must also
    carry its pair number and seed, the file's grammar must be the task's and its seed the
    reference's.

    Parameters
    ----------
    seed : int, optional
        The seed the file must have been labelled with (default: the one it records).
    reference : str, optional
        Where ``seed`` came from, named in the error when the file's differs.

    Raises
    ------
    LabelFileError
        The file is malformed, of another grammar, task or seed, has a line without a pair
        number, answers a pair twice, or ends in a cut-off line; the message names the line.
    """
    path = Path(path)
    records = read_label_records(path, grammar, task.task_space)
    answers = records.answers
    if not any(answer.phrase is not None for answer in answers):
        raise LabelFileError(path, None, "the label file holds no labelled pair")
    labeller = None
    phrases: dict[int, str] = {}
    same: set[int] = set()
    for answer in answers:
        if answer.pair is None:
            raise LabelFileError(
                path,
                answer.line,
                "this line has no pair number and seed; only files written by 'adverbs label' "
                "join on pairs",
            )
        if answer.grammar is not None and answer.grammar != grammar.name:
            raise LabelFileError(
                path,
                answer.line,
                f"labelled with the {answer.grammar!r} grammar, not the {task.name!r} task's "
                f"{grammar.name!r}",
            )
        if seed is None:
            seed = answer.seed
        if answer.seed != seed:
            source = f"the reference {reference}" if reference else "its first label"
            raise LabelFileError(
                path,
                answer.line,
                f"labelled on the pairs of seed {answer.seed!r}, but {source} has seed "
                f"{seed!r}; files of different seeds share no pairs",
            )
        if labeller is None and answer.labeller is not None:
            labeller = answer.labeller
        if answer.phrase is None:
            same.add(answer.pair)
        else:
            phrases[answer.pair] = answer.phrase
    # A labelled pair stands, and every answer has its pair number and seed.
    assert seed is not None
    repeats = {
        answer.pair: answer.phrase
        for answer in records.repeats
        if answer.seed == seed and answer.pair is not None
    }
    said = {*phrases.values(), *(p for p in repeats.values() if p is not None)}
    level_of = {phrase: signed_levels(grammar.parse(phrase)) for phrase in said}
    levels = {i: level_of[phrase] for i, phrase in phrases.items()}
    return PairAnswers(
        str(path), labeller, seed, phrases, levels, frozenset(same), repeats, level_of
    )


def _kappa(first: list[Fraction], second: list[Fraction]) -> float | None:
    """Cohen's kappa, or ``None`` when it is undefined (no pairs, or one category in all)."""
    from sklearn.metrics import cohen_kappa_score

    if not first or len(set(first) | set(second)) < 2:
        return None
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        kappa = cohen_kappa_score([str(v) for v in first], [str(v) for v in second])
    return None if not np.isfinite(kappa) else float(kappa)


def _share(count: int, total: int) -> dict:
    return {"agree": count, "fraction": count / total if total else None}


def compare_answers(answers: PairAnswers, reference: PairAnswers, axes) -> dict:
    """The agreement of ``answers`` with ``reference``, as a JSON-ready dict.

    ``compared`` are the pairs both gave a phrase for; the per-axis figures count those.
    """
    common = answers.answered & reference.answered
    compared = sorted(set(answers.phrases) & set(reference.phrases))
    per_axis = {}
    for k, axis in enumerate(axes):
        mine = [answers.levels[i][k] for i in compared]
        theirs = [reference.levels[i][k] for i in compared]
        pairs = list(zip(mine, theirs))
        per_axis[axis] = {
            "sign": _share(
                sum((a > 0) - (a < 0) == (b > 0) - (b < 0) for a, b in pairs), len(pairs)
            ),
            "exact": _share(sum(a == b for a, b in pairs), len(pairs)),
            "within_one": _share(sum(abs(a - b) <= 1 for a, b in pairs), len(pairs)),
            "kappa": _kappa(mine, theirs),
        }
    return {
        "path": answers.path,
        "labeller": answers.labeller,
        "labels": len(answers.phrases),
        "same": len(answers.same),
        "common": len(common),
        "compared": len(compared),
        "same_here_only": len((answers.same - reference.same) & common),
        "same_reference_only": len((reference.same - answers.same) & common),
        "same_both": len(answers.same & reference.same),
        "only_here": len(answers.answered - reference.answered),
        "only_reference": len(reference.answered - answers.answered),
        "axes": per_axis,
        "pairs": [
            {
                "pair": i,
                "phrase": answers.phrases[i],
                "reference_phrase": reference.phrases[i],
                "levels": [_number(v) for v in answers.levels[i]],
                "reference_levels": [_number(v) for v in reference.levels[i]],
            }
            for i in compared
        ],
    }


def self_agreement(answers: PairAnswers, axes) -> dict | None:
    """How the answers to the pairs shown again agree with the first answers to them (the
    person with themselves), as :func:`compare_answers` counts; ``None`` without repeats."""
    if not answers.repeats:
        return None

    def side(said: dict[int, str | None]) -> PairAnswers:
        phrases = {i: p for i, p in said.items() if p is not None}
        return PairAnswers(
            answers.path,
            answers.labeller,
            answers.seed,
            phrases,
            {i: answers.level_of[p] for i, p in phrases.items()},
            frozenset(i for i, p in said.items() if p is None),
        )

    first = side({i: answers.phrases.get(i) for i in answers.repeats})
    again = side(answers.repeats)
    figures = compare_answers(again, first, axes)
    return {
        "repeated": len(answers.repeats),
        "compared": figures["compared"],
        "same_both": figures["same_both"],
        "same_first_only": figures["same_reference_only"],
        "same_repeat_only": figures["same_here_only"],
        "axes": figures["axes"],
        "pairs": [
            {"pair": p["pair"], "phrase": p["reference_phrase"], "repeat_phrase": p["phrase"]}
            for p in figures["pairs"]
        ],
    }


def _number(value: Fraction) -> int | float:
    return int(value) if value.denominator == 1 else float(value)


def agreement_report(task: Task, grammar, paths, reference: str | Path | None = None) -> dict:
    """Every file of ``paths`` against ``reference`` (default: the first of ``paths``).

    The reference is read first and fixes the seed; a file that is the reference is not
    compared with itself.
    """
    paths = [Path(p) for p in paths]
    reference = paths[0] if reference is None else Path(reference)
    base = read_pair_answers(reference, task, grammar)
    others = [p for p in paths if not _same_file(p, reference)]
    files = [read_pair_answers(p, task, grammar, base.seed, str(reference)) for p in others]
    return {
        "task": task.name,
        "grammar": grammar.name,
        "axes": list(grammar.axes),
        "seed": base.seed,
        "reference": {
            "path": base.path,
            "labeller": base.labeller,
            "labels": len(base.phrases),
            "same": len(base.same),
            "self": self_agreement(base, grammar.axes),
        },
        "files": [
            {**compare_answers(f, base, grammar.axes), "self": self_agreement(f, grammar.axes)}
            for f in files
        ],
    }


def _same_file(a: Path, b: Path) -> bool:
    try:
        return a.samefile(b)
    except OSError:
        return a == b
