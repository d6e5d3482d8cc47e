"""The order a participant sees the pairs in, and which pairs they see twice.

*An order of their own.* Every participant labelling with one seed answers about the same pairs
(:func:`adverbs.skills.labels.label_file.pair_sequence`), so their files join on ``pair``; shown in
the seed's order, every participant would also meet them in the same order, and what is learnt along
the way (the first pairs judged while still unsure, the later ones tired) would fall on the same
pairs for everyone. With ``order="shuffled"`` the sequence is cut into blocks of ``block`` pairs
(the ``--pairs`` of the file's first run), and each block is shown in an order drawn from the seed
and the participant's name: pairs ``0 .. block-1`` first, in an order of that person's, then the
next block. A participant who calls no pair "same" sees exactly the first block. The order depends
on nothing but the seed, the name and the block, so a rerun shows the pairs left in the same order.

*Consistency checks.* With ``repeat_every = k`` (:data:`REPEAT_EVERY`, 10, for a person), after
every ``k``-th label the next pair shown is one labelled before, drawn from the same seed and
name among the pairs labelled and not yet repeated, never the one just labelled. The person is
not told which pairs are repeats; the answer is kept as a ``repeat`` record
(:mod:`adverbs.skills.labels.label_file`) and counts toward no label, so 30 labels with ``k = 10``
take 33 answers (more with "same"). ``adverbs agreement`` compares each repeat with the first
answer: a person's agreement with themselves.

The plan is kept in the label file as its ``study`` record, written before the file's first
answer; a file without one (written by ``adverbs label --simulated``, with ``--order seed
--repeat-every 0``, or by adverbs 0.2.0) is in the seed's order, without repeats.
"""

from __future__ import annotations

import hashlib
from dataclasses import asdict, dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np

from adverbs.skills.labels.label_file import STUDY, LabelFileError
from adverbs.skills.storage.journal import now

__all__ = ["StudyPlan", "ORDERS", "REPEAT_EVERY", "plain_plan"]

ORDERS = ("shuffled", "seed")
REPEAT_EVERY = 10
"""A person's default: after every 10th label, one pair labelled before is shown again."""


def _name_words(name: str) -> list[int]:
    """Four 32-bit words of the name's SHA-256: the participant's part of every seed here."""
    digest = hashlib.sha256(name.encode("utf-8")).digest()
    return [int.from_bytes(digest[i : i + 4], "little") for i in range(0, 16, 4)]


@lru_cache(maxsize=64)
def _block_order(seed: int, name: str, size: int, block: int) -> tuple[int, ...]:
    rng = np.random.default_rng([seed, *_name_words(name), 0, block])
    return tuple(int(i) for i in rng.permutation(size))


@dataclass(frozen=True)
class StudyPlan:
    """How one participant's pairs are ordered and which are repeated (see the module
    docstring)."""

    order: str
    labeller: str
    seed: int
    block: int
    repeat_every: int

    def __post_init__(self) -> None:
        if self.order not in ORDERS:
            raise ValueError(f"order must be one of {', '.join(ORDERS)}, got {self.order!r}")
        if self.block < 1 or self.repeat_every < 0:
            raise ValueError("block must be at least 1 and repeat_every at least 0")

    @property
    def plain(self) -> bool:
        """The seed's order without repeats: what a file without a study record holds."""
        return self.order == "seed" and self.repeat_every == 0

    def pair_at_position(self, position: int) -> int:
        """The pair number shown ``position``-th (from 0) among the pairs not yet seen."""
        if self.order == "seed":
            return position
        block, offset = divmod(position, self.block)
        return (
            block * self.block + _block_order(self.seed, self.labeller, self.block, block)[offset]
        )

    def repeats_due(self, labels: int) -> int:
        """How many consistency checks ``labels`` labels call for."""
        return labels // self.repeat_every if self.repeat_every else 0

    def choose_repeat(self, labelled: list[int], repeated: set[int]) -> int | None:
        """The pair to show again: one of ``labelled`` (pair numbers in the order labelled) not
        in ``repeated``, never the last labelled while another is left; ``None`` when none is."""
        candidates = [pair for pair in labelled if pair not in repeated]
        if len(candidates) > 1 and candidates[-1] == labelled[-1]:
            candidates.pop()
        if not candidates:
            return None
        rng = np.random.default_rng([self.seed, *_name_words(self.labeller), 1, len(repeated)])
        return sorted(candidates)[int(rng.integers(len(candidates)))]

    def record(self) -> dict[str, Any]:
        """The label file's study record."""
        return {"kind": STUDY, **asdict(self), "at": now()}

    @classmethod
    def from_record(cls, record: dict[str, Any], path: Path) -> StudyPlan:
        """The plan of a label file's study record.

        Raises
        ------
        LabelFileError
            The record lacks a field or holds one of the wrong type.
        """
        fields = {"order": str, "labeller": str, "seed": int, "block": int, "repeat_every": int}
        values: dict[str, Any] = {}  # each checked against its field's type
        for name, kind in fields.items():
            value = record.get(name)
            if not isinstance(value, kind) or isinstance(value, bool):
                raise LabelFileError(
                    path,
                    record.get("line"),
                    f"the study record's {name!r} must be "
                    f"{'text' if kind is str else 'a whole number'}, got "
                    f"{value!r}",
                )
            values[name] = value
        try:
            return cls(**values)
        except ValueError as error:
            raise LabelFileError(path, record.get("line"), f"the study record: {error}") from None


def plain_plan(labeller: str, seed: int) -> StudyPlan:
    """The seed's order without repeats."""
    return StudyPlan("seed", labeller, seed, 1, 0)
