"""Which pairs a participant labels and what they are shown next.

*Assignment.* The study's pool is pairs ``0 .. pairs-1`` of its seed
(:func:`adverbs.skills.labels.seed_pairs.pair_at`). With ``assignment = "balanced"`` a new
participant gets the ``pairs_per_participant`` pairs held by the fewest participants so far
(:func:`balanced_pairs`; ties broken by a draw from the seed and the participant's number), so
with ``N`` participants each pair is held by ``N k / pairs`` of them, give or take one: the
paper's 50 pairs over N workers. Participants who were excluded, or who began and have not
answered for ``abandon_after_minutes``, hold nothing for the balance (a participant who comes
back still finishes their pairs). With ``assignment = "same"`` everyone gets pairs
``0 .. k-1``.

*Order.* A participant's pairs are shown in the order of
:class:`~adverbs.skills.human.study.StudyPlan` for their code (with ``block = pairs``), which is
the order their exported label file's study record states.

*What comes next* (:func:`next_item`), from the answers standing: the practice pairs first, in
the study file's order; then the participant's pairs, with a known-answer check after every
``k / (checks + 1)`` answers and, after every ``repeat_every``-th label, a pair labelled before
shown again (:meth:`StudyPlan.choose_repeat`; the participant is told neither). Undo withdraws
the last answer standing, so the item it answered comes next again.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import numpy as np

from adverbs import AdverbError
from adverbs.skills.core.protocols import Task
from adverbs.skills.human.study import StudyPlan
from adverbs.skills.labels.seed_pairs import pair_at
from adverbs.skills.study.config import KnownAnswer, StudyConfig, StudyFileError
from adverbs.skills.study.toml_reader import key_positions

__all__ = [
    "Item",
    "Standing",
    "balanced_pairs",
    "participant_order",
    "next_item",
    "check_positions",
    "passes",
    "check_against_task",
]

PRACTICE, PAIR, REPEAT, CHECK = "practice", "pair", "repeat", "check"


@dataclass(frozen=True)
class Item:
    """One thing to answer: a practice pair, a pair of the pool, a repeat of one, or a check.

    ``number`` is the pair's number in the pool (for pairs and repeats) or the practice pair's
    or check's index in the study file.
    """

    kind: str
    number: int

    @property
    def picture(self) -> str:
        """The picture's name: a repeat shows its pair's picture again."""
        return f"{PAIR if self.kind == REPEAT else self.kind}-{self.number}"


@dataclass(frozen=True)
class Standing:
    """An answer that stands (not withdrawn): its item and phrase (``None``: "same")."""

    item: Item
    phrase: str | None


def pictured(config: StudyConfig, item: Item, space) -> tuple[np.ndarray, np.ndarray]:
    """τ and τ' of an item."""
    if item.kind in (PAIR, REPEAT):
        return pair_at(space, config.seed, item.number)
    known = (config.practice if item.kind == PRACTICE else config.checks)[item.number]
    return np.asarray(known.tau), np.asarray(known.tau_prime)


def every_item(config: StudyConfig) -> list[Item]:
    """Every item with a picture of its own: the practice pairs, the pool, the checks."""
    return (
        [Item(PRACTICE, j) for j in range(len(config.practice))]
        + [Item(PAIR, i) for i in range(config.pairs)]
        + [Item(CHECK, j) for j in range(len(config.checks))]
    )


def balanced_pairs(config: StudyConfig, held: dict[int, int], participant: int) -> list[int]:
    """The pairs a new participant (the ``participant``-th, from 1) gets: the
    ``pairs_per_participant`` held by the fewest participants (``held``: pair -> how many hold
    it), ties broken by a draw from the seed and the participant's number."""
    k = config.pairs_per_participant
    if config.assignment == "same":
        return list(range(k))
    rng = np.random.default_rng([config.seed, 2, participant])
    tie = rng.permutation(config.pairs)
    ranked = sorted(range(config.pairs), key=lambda pair: (held.get(pair, 0), tie[pair]))
    return sorted(ranked[:k])


def participant_order(config: StudyConfig, code: str, pairs: Iterable[int]) -> list[int]:
    """``pairs`` in the order the participant ``code`` sees them."""
    plan = study_plan(config, code)
    rank = {plan.pair_at_position(position): position for position in range(config.pairs)}
    return sorted(pairs, key=lambda pair: rank[pair])


def study_plan(config: StudyConfig, code: str) -> StudyPlan:
    """The participant's :class:`StudyPlan` (their order and repeats; their label file's)."""
    return StudyPlan(config.order, code, config.seed, config.pairs, config.repeat_every)


def check_positions(config: StudyConfig) -> list[int]:
    """After how many answers to the participant's pairs each check comes."""
    count, k = len(config.checks), config.pairs_per_participant
    return [max(1, round((j + 1) * k / (count + 1))) for j in range(count)]


def next_item(
    config: StudyConfig, code: str, order: Sequence[int], standing: Sequence[Standing]
) -> Item | None:
    """What the participant answers next, or ``None`` when they are done (see the module
    docstring)."""
    answered = {(s.item.kind, s.item.number) for s in standing}
    for j in range(len(config.practice)):
        if (PRACTICE, j) not in answered:
            return Item(PRACTICE, j)
    pairs_answered = sum(1 for s in standing if s.item.kind == PAIR)
    for j, after in enumerate(check_positions(config)):
        if after <= pairs_answered and (CHECK, j) not in answered:
            return Item(CHECK, j)
    plan = study_plan(config, code)
    labelled = [s.item.number for s in standing if s.item.kind == PAIR and s.phrase is not None]
    repeated = {s.item.number for s in standing if s.item.kind == REPEAT}
    if plan.repeats_due(len(labelled)) > len(repeated):
        repeat = plan.choose_repeat(labelled, repeated)
        if repeat is not None:
            return Item(REPEAT, repeat)
    for pair in order:
        if (PAIR, pair) not in answered:
            return Item(PAIR, pair)
    return None


def reading_signs(grammar, phrase: str | None) -> np.ndarray | None:
    """The sign of the phrase's shift on each axis (``None`` for "same" or a rejected one)."""
    if phrase is None:
        return None
    try:
        raw = grammar.parse(phrase).raw
    except AdverbError:
        return None
    return np.sign(np.asarray([float(v) for v in raw]))


def passes(grammar, check: KnownAnswer, phrase: str | None) -> bool:
    """Whether an answer to a known-answer check fits it: on every axis the expected phrase
    moves, the answer moves the same way (axes it leaves alone are the participant's to
    mention or not); "same" never fits."""
    expected, given = reading_signs(grammar, check.expect), reading_signs(grammar, phrase)
    if expected is None or given is None:
        return False
    moved = expected != 0
    return bool(np.all(given[moved] == expected[moved]))


def check_against_task(config: StudyConfig, task: Task, grammar) -> None:
    """Refuse practice pairs and checks that do not fit the task: τ of another length or
    outside the task space, an expected phrase the task's grammar does not read.

    Raises
    ------
    StudyFileError
        Naming the line of the offending key.
    """
    if config.task != task.name:
        raise StudyFileError(config.path, None, None, f"the study is of task {config.task!r}")
    try:
        positions = key_positions(config.path.read_text(encoding="utf-8"))
    except OSError:
        positions = {}
    space = task.task_space
    for table, answers in (("practice", config.practice), ("checks.pair", config.checks)):
        for index, known in enumerate(answers):

            def fail(key: str, message: str, table=table, index=index):
                line, column = positions.get((table, index, key), (None, None))
                raise StudyFileError(
                    config.path, line, column, f"{table} {index + 1}: {key}: {message}"
                )

            for key, tau in (("tau", known.tau), ("tau_prime", known.tau_prime)):
                if len(tau) != space.dim:
                    fail(key, f"must have {space.dim} numbers ({', '.join(space.names)})")
                if not space.contains(tau):
                    fail(key, f"{list(tau)} lies outside the task space of {task.name}")
            if known.expect is not None:
                try:
                    grammar.parse(known.expect)
                except AdverbError as error:
                    fail("expect", f"{known.expect!r}: {getattr(error, 'message', error)}")
