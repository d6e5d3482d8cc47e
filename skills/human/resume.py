"""A label file already begun, going on: the pairs it has answered and the plan it was begun
with, checked against the options of the run that resumes it."""

from __future__ import annotations

from pathlib import Path

from adverbs.skills.human.study import StudyPlan, plain_plan
from adverbs.skills.labels.label_file import LabelAnswer, LabelFileError, LabelRecords

__all__ = ["answered_pairs", "resumed_plan"]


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
            raise LabelFileError(
                path,
                answer.line,
                "this line has no pair number and seed, so the file was not "
                "written by 'adverbs label' and cannot be resumed; choose "
                "another --out",
            )
        if answer.seed != seed:
            raise LabelFileError(
                path,
                answer.line,
                f"the file holds pairs of seed {answer.seed}; rerun with --seed "
                f"{answer.seed} or choose another --out",
            )
        answered[answer.pair] = answer.phrase is not None
    return answered


def resumed_plan(
    records: LabelRecords,
    path: Path,
    seed: int,
    who: str,
    order: str | None,
    repeat_every: int | None,
    block: int,
    defaults: tuple[str, int],
) -> StudyPlan:
    """The file's plan, or a new one from the options; options that contradict the file's
    plan are refused, saying what to pass instead."""
    if records.study is not None:
        plan = StudyPlan.from_record(records.study, path)
        line = records.study["line"]
        if plan.seed != seed:
            raise LabelFileError(
                path,
                line,
                f"the file holds pairs of seed {plan.seed}; rerun "
                f"with --seed {plan.seed} or choose another --out",
            )
        if plan.labeller != who and not plan.plain:
            raise LabelFileError(
                path,
                line,
                f"the file is {plan.labeller!r}'s, its pairs in "
                f"the order drawn for that name; rerun with --who "
                f"{plan.labeller!r} or choose another --out",
            )
    elif records.answers or records.repeats or records.withdrawn:
        plan = plain_plan(who, seed)
    else:
        return StudyPlan(
            order or defaults[0],
            who,
            seed,
            max(1, block),
            defaults[1] if repeat_every is None else repeat_every,
        )
    wrong = [
        f"--{name.replace('_', '-')} {value}"
        for name, value, given in (
            ("order", plan.order, order),
            ("repeat_every", plan.repeat_every, repeat_every),
        )
        if given is not None and given != value
    ]
    if wrong:
        raise LabelFileError(
            path,
            None,
            f"the file was begun with {' and '.join(wrong)}; "
            f"rerun with those (or without the options), or "
            f"choose another --out",
        )
    return plan
