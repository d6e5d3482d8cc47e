"""The simulated crowd worker of the Fetch Place experiment.

The worker is shown two placements of the block, the table from above and from the side
(:func:`adverbs.skills.fetch_place.render.pair_picture`), and says how much the block in the
second lies higher or lower, to the left or right, further or closer than the block in the
first, in the robot's frame (:func:`adverbs.skills.fetch_place.views.place_axes`): "higher" is
up from the table, "right" the robot's right (world -y), "further" away from the robot (+x).

It is Fetch Slide's worker on three axes: on each axis a level by the size of the displacement
seen (Spiegel & Konidaris 2022, Algorithm 1's scale)::

    none      |d| <= 2 cm        (under half the block's edge: too small to mention)
    a little  |d| <= 6 cm
    bare      |d| <= 15 cm       ("higher", "to the left", "further away")
    much      |d| >  15 cm

written as words ("a little higher, much more to the left and further away"); every phrase is
parsed back through the ``fetch-place`` grammar and must mean the levels intended. The region
is 30 cm wide and deep and 45 cm high, so the thresholds are Fetch Slide's (2, 7, 20 cm on a
table of 52 by 60 cm) scaled to it.

Noise, each a parameter (all zero gives the noiseless worker above), as Fetch Slide's worker:

- ``perception``: the standard deviation (metres) of the worker's error in seeing each
  displacement, with a relative error growing alike (1 cm of ``perception`` adds 10 % of the
  displacement seen);
- ``threshold_spread``: each worker's thresholds are the ones above times
  ``exp(threshold_spread * N(0, 1))``, drawn once per worker;
- ``omission``: the probability of leaving out one of the axes (any one of them alike) when
  two or more deserve a word;
- ``synonyms``: the probability of saying a degree or a direction with another word of the same
  meaning ("slightly", "a lot", "more to the left", "closer to the robot") and of naming the
  axes in another order.

*Quantities.* With ``quantities`` the worker says how far in centimetres instead of a degree
word, on each axis worth a word: "12 cm higher, 3.5 cm to the left and 5 cm closer", each number
an estimate of the displacement seen off by ``estimation`` (Weber's law,
:mod:`adverbs.skills.labels.quantities`), rounded as people round and at most the axis's
measure in the grammar (45 cm of height, 30 cm each way on the table).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from adverbs.skills.fetch_place.views import place_axes
from adverbs.skills.labels.quantities import (
    WEBER,
    checked_quantities,
    estimate,
    number_text,
    round_nicely,
)
from adverbs.skills.labels.wording import (
    LARGE,
    SMALL,
    checked,
    degree_words,
    grammar_order,
    in_grammar_order,
    level,
    levels_of,
    omit_one_of_many,
    seen_by_copies,
)

THRESHOLDS = (0.02, 0.06, 0.15)
"""(none, bare, much) thresholds of the noiseless worker, in metres of displacement seen."""

AXES = ("height", "side", "reach")
SMALL_DEGREES = ("a little", "slightly", "a bit", "a tad", "a little bit")
LARGE_DEGREES = ("much", "a lot", "far", "way")
DIRECTION_WORDS = {
    ("height", +1): ("higher", "higher up", "up"),
    ("height", -1): ("lower", "lower down", "down"),
    ("side", +1): ("to the right", "right"),
    ("side", -1): ("to the left", "left"),
    ("reach", +1): (
        "further away",
        "further from the robot",
        "farther away",
        "away from the robot",
    ),
    ("reach", -1): ("closer", "closer to the robot", "nearer", "towards the robot"),
}


def omit_one(levels: Sequence[int], probability: float, rng) -> tuple[int, ...]:
    """With ``probability``, when two or more axes deserve a word, leave one of them out (each
    of those equally likely): a person who mentions only what struck them most."""
    levels = tuple(int(v) for v in levels)
    said = [i for i, value in enumerate(levels) if value]
    if probability and len(said) >= 2 and rng.random() < probability:
        dropped = said[int(rng.integers(len(said)))]
        levels = tuple(0 if i == dropped else value for i, value in enumerate(levels))
    return levels


class CrowdWorker:
    """A simulated crowd worker: ``describe(first, second)`` -> a phrase or None.

    Parameters
    ----------
    grammar : adverbs grammar
        The ``fetch-place`` grammar; every phrase goes through its ``parse``.
    perception, threshold_spread, omission, synonyms : float
        Noise levels (see the module docstring).
    rng : numpy.random.Generator, optional
        The source of all noise and word choice.
    thresholds : (float, float, float)
        The worker's (none, bare, much) thresholds before ``threshold_spread``.
    quantities : bool
        Say centimetres rather than degree words.
    estimation : float
        The relative error of a quantity said (0.15: 15 %).
    """

    def __init__(
        self,
        grammar,
        perception: float = 0.0,
        threshold_spread: float = 0.0,
        omission: float = 0.0,
        synonyms: float = 0.0,
        rng: np.random.Generator | None = None,
        thresholds: Sequence[float] = THRESHOLDS,
        quantities: bool = False,
        estimation: float = WEBER,
    ) -> None:
        for name, value in (
            ("perception", perception),
            ("threshold_spread", threshold_spread),
            ("omission", omission),
            ("synonyms", synonyms),
        ):
            if not np.isfinite(value) or value < 0:
                raise ValueError(f"{name} must be a non-negative number, got {value!r}")
        if omission > 1 or synonyms > 1:
            raise ValueError("omission and synonyms are probabilities in [0, 1]")
        if not np.isfinite(estimation) or estimation < 0:
            raise ValueError(f"estimation must be a non-negative number, got {estimation!r}")
        self.quantities = bool(quantities)
        self.estimation = float(estimation)
        thresholds = tuple(float(t) for t in thresholds)
        if len(thresholds) != 3 or not (0 <= thresholds[0] < thresholds[1] < thresholds[2]):
            raise ValueError(f"thresholds must be 0 <= none < bare < much, got {thresholds}")
        missing = set(AXES) - set(grammar.axes)
        if missing:
            raise ValueError(f"grammar {grammar.name!r} has no axis {sorted(missing)}")
        self.grammar = grammar
        self.perception = float(perception)
        self.omission = float(omission)
        self.synonyms = float(synonyms)
        self.rng = rng if rng is not None else np.random.default_rng(0)
        self.threshold_spread = float(threshold_spread)
        self.base_thresholds = thresholds
        spread = np.exp(threshold_spread * self.rng.standard_normal()) if threshold_spread else 1.0
        self.thresholds = tuple(t * spread for t in thresholds)
        self._small = degree_words(grammar, SMALL_DEGREES, SMALL)
        self._large = degree_words(grammar, LARGE_DEGREES, LARGE)
        self._order = grammar_order(grammar, AXES)

    def _seen(self, seen: np.ndarray, rng) -> np.ndarray:
        if not self.perception:
            return seen
        relative = self.perception / 0.1
        return seen * np.exp(relative * rng.standard_normal(seen.shape)) + (
            self.perception * rng.standard_normal(seen.shape)
        )

    def perceive(self, first: Sequence[float], second: Sequence[float]) -> np.ndarray:
        """The (up, right, further) displacement the worker sees between the two blocks."""
        delta = np.asarray(second, dtype=float) - np.asarray(first, dtype=float)
        return self._seen(place_axes(delta), self.rng)

    def levels(self, first: Sequence[float], second: Sequence[float]) -> tuple[int, ...]:
        """The signed (height, side, reach) levels the worker will put into words."""
        seen = self.perceive(first, second)
        said = [int(np.sign(d)) * level(abs(d), self.thresholds) for d in seen]
        return omit_one(said, self.omission, self.rng)

    def sample_levels(
        self, first: Sequence[float], seconds: np.ndarray, copies: int, rng: np.random.Generator
    ) -> np.ndarray:
        """What ``copies`` workers drawn from this worker's noise model (each with thresholds
        of their own) make of each of ``seconds`` seen after ``first``: signed levels of shape
        ``(copies, m, axes)`` in the grammar's axis order. :meth:`levels` vectorised, each
        copy's draws shared by every one of ``seconds``
        (:func:`~adverbs.skills.labels.wording.seen_by_copies`; ``rng`` is the caller's, this
        worker's own stream is left alone)."""
        delta = np.atleast_2d(np.asarray(seconds, dtype=float)) - np.asarray(first, dtype=float)
        relative = self.perception / 0.1
        seen = seen_by_copies(place_axes(delta), copies, relative, self.perception, rng)
        spread = np.ones(copies)
        if self.threshold_spread:
            spread = np.exp(self.threshold_spread * rng.standard_normal(copies))
        thresholds = [t * spread[:, None, None] for t in self.base_thresholds]
        said = np.sign(seen).astype(int) * levels_of(np.abs(seen), thresholds)
        said = omit_one_of_many(said, self.omission, rng, per_copy=True)
        out = np.zeros(said.shape[:-1] + (len(self.grammar.axes),), dtype=int)
        out[..., self._order] = said
        return out

    def _vary(self) -> bool:
        return bool(self.synonyms) and self.rng.random() < self.synonyms

    def _choose(self, words: Sequence[str]) -> str:
        return words[int(self.rng.integers(len(words)))] if self._vary() else words[0]

    def words(self, levels: Sequence[int]) -> str | None:
        """Signed (height, side, reach) levels as a phrase, or None when all are 0."""
        parts = []
        for axis, value in zip(AXES, levels):
            if value == 0:
                continue
            direction = self._choose(DIRECTION_WORDS[(axis, int(np.sign(value)))])
            if axis == "side" and self._vary():
                direction = f"more {direction}"
            magnitude = abs(value)
            if magnitude == 2:
                parts.append(direction)
                continue
            word = self._choose(self._small if magnitude == 1 else self._large)
            parts.append(f"{word} {direction}")
        if not parts:
            return None
        if len(parts) > 1 and self._vary():
            parts = [parts[i] for i in self.rng.permutation(len(parts))]
        if len(parts) == 1:
            return parts[0]
        return ", ".join(parts[:-1]) + " and " + parts[-1]

    def raw(self, levels: Sequence[int]) -> tuple[int, ...]:
        """The levels in the grammar's axis order (what its parse of the words must give)."""
        return in_grammar_order(self.grammar, AXES, levels)

    def describe(self, first: Sequence[float], second: Sequence[float]) -> str | None:
        """How the block at ``second`` lies relative to the block at ``first``, in words."""
        if self.quantities:
            return self.measured(first, second)
        levels = self.levels(first, second)
        return checked(self.grammar, self.words(levels), self.raw(levels))

    def measured(self, first: Sequence[float], second: Sequence[float]) -> str | None:
        """How far the block at ``second`` lies from the block at ``first``, in centimetres on
        each axis worth a word (see the module docstring), or None with nothing to say."""
        seen = self.perceive(first, second)
        said = [int(np.sign(d)) * level(abs(d), self.thresholds) for d in seen]
        levels = omit_one(said, self.omission, self.rng)
        measures = dict(zip(self.grammar.axes, self.grammar.measures))
        parts, amounts = [], {}
        for index, (axis, value) in enumerate(zip(AXES, levels)):
            if value == 0:
                continue
            centimetres = round_nicely(100 * estimate(abs(seen[index]), self.estimation, self.rng))
            metres = min(centimetres / 100, measures[axis].maximum)
            sign = 1 if seen[index] > 0 else -1
            direction = DIRECTION_WORDS[(axis, sign)][0]
            parts.append(f"{number_text(metres * 100)} cm {direction}")
            amounts[axis] = sign * metres
        if not parts:
            return None
        if len(parts) > 1 and self._vary():
            parts = [parts[i] for i in self.rng.permutation(len(parts))]
        phrase = parts[0] if len(parts) == 1 else ", ".join(parts[:-1]) + " and " + parts[-1]
        raw = self.raw([2 * (1 if amounts[a] > 0 else -1) if a in amounts else 0 for a in AXES])
        meant = [amounts.get(axis) for axis in self.grammar.axes]
        return checked_quantities(self.grammar, phrase, raw, meant)
