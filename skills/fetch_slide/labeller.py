"""The simulated crowd worker of the Fetch Slide experiment.

As in the paper's labelling task (Spiegel & Konidaris 2022, sec. 4.2), the worker is shown two
pictures of the table from above (:func:`adverbs.skills.fetch_slide.render.pair_picture`) and says
how much the puck in the second lies higher, lower, left or right of the puck in the first. The
pictures put the robot at the bottom, so the worker's axes are the picture's
(:func:`adverbs.skills.fetch_slide.table.picture_axes`): "higher" is away from the robot
(world +x) and "right" is the robot's right (world -y).

On each axis the worker gives a level by the size of the displacement it sees::

    none      |d| <= 2 cm        (about the width of the puck's rim: too small to mention)
    a little  |d| <= 7 cm
    bare      |d| <= 20 cm       ("higher", "to the left")
    much      |d| >  20 cm

and writes the levels as words ("a little higher and much more to the left"); every phrase is
parsed back through the ``fetch-slide`` grammar and must mean the levels intended.

Noise, each a parameter (all zero gives the noiseless worker above):

- ``perception``: the standard deviation (metres) of the worker's error in seeing each
  displacement, with a relative error growing alike (1 cm of ``perception`` adds 10 % of the
  displacement seen);
- ``threshold_spread``: workers differ: each worker's three thresholds are the ones above times
  ``exp(threshold_spread * N(0, 1))``, drawn once per worker;
- ``omission``: the probability of leaving out one of two axes that both deserve a word;
- ``synonyms``: the probability of saying a degree or a direction with another word of the same
  meaning ("slightly", "a lot", "more to the left", "left") and of naming the axes the other way
  round.

*Quantities.* With ``quantities`` the worker says how far in centimetres instead of a degree
word, on each axis worth a word: "10 cm higher and 3.5 cm to the left", each number an estimate
of the displacement seen off by ``estimation`` (Weber's law,
:mod:`adverbs.skills.labels.quantities`) and rounded as people round.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike

from adverbs.skills.fetch_slide.table import picture_axes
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
    omit_one,
    omit_one_of_many,
    seen_by_copies,
)

THRESHOLDS = (0.02, 0.07, 0.20)
"""(none, bare, much) thresholds of the noiseless worker, in metres of displacement seen."""

SMALL_DEGREES = ("a little", "slightly", "a bit", "a tad", "a little bit")
LARGE_DEGREES = ("much", "a lot", "far", "way")
DIRECTION_WORDS = {
    ("vertical", +1): ("higher",),
    ("vertical", -1): ("lower",),
    ("horizontal", +1): ("to the right", "right"),
    ("horizontal", -1): ("to the left", "left"),
}
AXES = ("vertical", "horizontal")


def levels_between(
    first: ArrayLike, second: ArrayLike, thresholds: Sequence[float] = THRESHOLDS
) -> tuple[int, int]:
    """Signed (vertical, horizontal) levels of where ``second`` lies as seen from ``first``."""
    up, right = picture_axes(np.asarray(second, dtype=float) - np.asarray(first, dtype=float))
    return (
        int(np.sign(up)) * level(abs(up), thresholds),
        int(np.sign(right)) * level(abs(right), thresholds),
    )


class CrowdWorker:
    """A simulated crowd worker: ``describe(first, second)`` -> a phrase or None.

    Parameters
    ----------
    grammar : adverbs grammar
        The ``fetch-slide`` grammar; every phrase goes through its ``parse``.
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

    def perceive(self, first: ArrayLike, second: ArrayLike) -> np.ndarray:
        """The (up, right) displacement the worker sees between the two pucks."""
        seen = picture_axes(np.asarray(second, dtype=float) - np.asarray(first, dtype=float))
        if self.perception:
            relative = self.perception / 0.1
            seen = seen * np.exp(
                relative * self.rng.standard_normal(2)
            ) + self.perception * self.rng.standard_normal(2)
        return seen

    def levels(self, first: ArrayLike, second: ArrayLike) -> tuple[int, int]:
        """The signed (vertical, horizontal) levels the worker will put into words."""
        up, right = self.perceive(first, second)
        vertical = int(np.sign(up)) * level(abs(up), self.thresholds)
        horizontal = int(np.sign(right)) * level(abs(right), self.thresholds)
        return omit_one((vertical, horizontal), self.omission, self.rng)

    def sample_levels(
        self, first: ArrayLike, seconds: np.ndarray, copies: int, rng: np.random.Generator
    ) -> np.ndarray:
        """What ``copies`` workers drawn from this worker's noise model (each with thresholds
        of their own) make of each of ``seconds`` seen after ``first``: signed levels of shape
        ``(copies, m, axes)`` in the grammar's axis order. :meth:`levels` vectorised, each
        copy's draws shared by every one of ``seconds``
        (:func:`~adverbs.skills.labels.wording.seen_by_copies`; ``rng`` is the caller's, this
        worker's own stream is left alone)."""
        delta = np.atleast_2d(np.asarray(seconds, dtype=float)) - np.asarray(first, dtype=float)
        relative = self.perception / 0.1
        seen = seen_by_copies(picture_axes(delta[:, :2]), copies, relative, self.perception, rng)
        spread = np.ones(copies)
        if self.threshold_spread:
            spread = np.exp(self.threshold_spread * rng.standard_normal(copies))
        thresholds = [t * spread[:, None] for t in self.base_thresholds]
        said = np.sign(seen).astype(int) * levels_of(
            np.abs(seen), [t[..., None] for t in thresholds]
        )
        said = omit_one_of_many(said, self.omission, rng, per_copy=True)
        out = np.zeros(said.shape[:-1] + (len(self.grammar.axes),), dtype=int)
        out[..., grammar_order(self.grammar, AXES)] = said
        return out

    def _vary(self) -> bool:
        return bool(self.synonyms) and self.rng.random() < self.synonyms

    def words(self, levels: tuple[int, int]) -> str | None:
        """Signed (vertical, horizontal) levels as a phrase, or None when both are 0."""
        parts = []
        for axis, value in zip(AXES, levels):
            if value == 0:
                continue
            directions = DIRECTION_WORDS[(axis, int(np.sign(value)))]
            direction = (
                directions[self.rng.integers(len(directions))] if self._vary() else directions[0]
            )
            comparative = axis == "horizontal" and self._vary()
            if comparative:
                direction = f"more {direction}"
            magnitude = abs(value)
            if magnitude == 2:
                parts.append(direction)
                continue
            choices = self._small if magnitude == 1 else self._large
            word = choices[self.rng.integers(len(choices))] if self._vary() else choices[0]
            parts.append(f"{word} {direction}")
        if not parts:
            return None
        if len(parts) == 2 and self._vary():
            parts.reverse()
        return " and ".join(parts)

    def raw(self, levels: tuple[int, int]) -> tuple[int, ...]:
        """The levels in the grammar's axis order (what its parse of the words must give)."""
        return in_grammar_order(self.grammar, AXES, levels)

    def describe(self, first: ArrayLike, second: ArrayLike) -> str | None:
        """How the puck at ``second`` lies relative to the puck at ``first``, in words."""
        if self.quantities:
            return self.measured(first, second)
        levels = self.levels(first, second)
        return checked(self.grammar, self.words(levels), self.raw(levels))

    def measured(self, first: ArrayLike, second: ArrayLike) -> str | None:
        """How far the puck at ``second`` lies from the puck at ``first``, in centimetres (see
        the module docstring), or None with nothing to say."""
        seen = self.perceive(first, second)
        vertical = int(np.sign(seen[0])) * level(abs(seen[0]), self.thresholds)
        horizontal = int(np.sign(seen[1])) * level(abs(seen[1]), self.thresholds)
        levels = omit_one((vertical, horizontal), self.omission, self.rng)
        measures = dict(zip(self.grammar.axes, self.grammar.measures))
        parts, amounts = [], {}
        for index, (axis, value) in enumerate(zip(AXES, levels)):
            if value == 0:
                continue
            centimetres = round_nicely(100 * estimate(abs(seen[index]), self.estimation, self.rng))
            metres = min(centimetres / 100, measures[axis].maximum)
            centimetres = metres * 100
            sign = 1 if seen[index] > 0 else -1
            direction = DIRECTION_WORDS[(axis, sign)][0]
            parts.append(f"{number_text(centimetres)} cm {direction}")
            amounts[axis] = sign * metres
        if not parts:
            return None
        raw = in_grammar_order(
            self.grammar,
            AXES,
            [2 * (1 if amounts[a] > 0 else -1) if a in amounts else 0 for a in AXES],
        )
        meant = [amounts.get(axis) for axis in self.grammar.axes]
        return checked_quantities(self.grammar, " and ".join(parts), raw, meant)
