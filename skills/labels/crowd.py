"""The simulated crowd worker of the Fetch experiments, whatever the body: a person shown two
executions who says how far, on each of the body's axes, the object in the second lies from the
object in the first.

On each axis the worker gives a level by the size of the displacement seen, against three
thresholds in metres (Spiegel & Konidaris 2022, Algorithm 1's scale), and writes the levels as
words; every phrase is parsed back through the body's grammar and must mean the levels intended.
A body subclasses :class:`CrowdWorker` with its own facts: its axes and how a world
displacement is seen on them (:meth:`CrowdWorker.seen_axes`), its thresholds, and its words.

Noise, each a parameter (all zero gives the noiseless worker):

- ``perception``: the standard deviation (metres) of the worker's error in seeing each
  displacement, with a relative error growing alike (1 cm of ``perception`` adds 10 % of the
  displacement seen);
- ``threshold_spread``: each worker's thresholds are the body's times
  ``exp(threshold_spread * N(0, 1))``, drawn once per worker;
- ``omission``: the probability of leaving out one of the axes when two or more deserve a word;
- ``synonyms``: the probability of saying a degree or a direction with another word of the same
  meaning and of naming the axes in another order.

*Quantities.* With ``quantities`` the worker says how far in centimetres instead of a degree
word, on each axis worth a word, each number an estimate of the displacement seen off by
``estimation`` (Weber's law, :mod:`adverbs.skills.labels.quantities`), rounded as people round
and at most the axis's measure in the grammar.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import ClassVar

import numpy as np
from numpy.typing import ArrayLike

from adverbs.skills.labels import quantities, wording

__all__ = ["CrowdWorker", "perceived"]


def perceived(seen: np.ndarray, perception: float, rng: np.random.Generator) -> np.ndarray:
    """The displacements ``seen`` (metres, any shape) as a worker of ``perception`` sees them:
    ``seen · exp(perception / 0.1 · z₁) + perception · z₂``, ``z₁, z₂`` standard normal."""
    if not perception:
        return seen
    relative = perception / 0.1
    return seen * np.exp(relative * rng.standard_normal(seen.shape)) + (
        perception * rng.standard_normal(seen.shape)
    )


class CrowdWorker:
    """A simulated crowd worker: ``describe(first, second)`` -> a phrase or None.

    A body's worker sets the class attributes and :meth:`seen_axes`.

    Parameters
    ----------
    grammar : adverbs grammar
        The body's grammar; every phrase goes through its ``parse``.
    perception, threshold_spread, omission, synonyms : float
        Noise levels (see the module docstring).
    rng : numpy.random.Generator, optional
        The source of all noise and word choice.
    thresholds : (float, float, float), optional
        The worker's (none, bare, much) thresholds before ``threshold_spread`` (the body's
        :attr:`THRESHOLDS` by default).
    quantities : bool
        Say centimetres rather than degree words.
    estimation : float
        The relative error of a quantity said (0.15: 15 %).
    """

    AXES: ClassVar[tuple[str, ...]]
    """The worker's axes, in the order it names them."""
    THRESHOLDS: ClassVar[tuple[float, float, float]]
    """(none, bare, much) thresholds of the noiseless worker, in metres of displacement seen."""
    SMALL_DEGREES: ClassVar[tuple[str, ...]]
    LARGE_DEGREES: ClassVar[tuple[str, ...]]
    DIRECTION_WORDS: ClassVar[Mapping[tuple[str, int], tuple[str, ...]]]
    """(axis, sign) -> the words for that direction, the usual one first."""
    COMPARATIVE_AXIS: ClassVar[str]
    """The axis whose direction the worker may say as a comparative ("more to the left")."""
    REORDERS_MEASURES: ClassVar[bool] = True
    """Whether ``synonyms`` also reorders the axes of a phrase of quantities."""

    def __init__(
        self,
        grammar,
        perception: float = 0.0,
        threshold_spread: float = 0.0,
        omission: float = 0.0,
        synonyms: float = 0.0,
        rng: np.random.Generator | None = None,
        thresholds: Sequence[float] | None = None,
        quantities: bool = False,
        estimation: float = quantities.WEBER,
    ) -> None:
        wording.check_noise(
            {
                "perception": perception,
                "threshold_spread": threshold_spread,
                "omission": omission,
                "synonyms": synonyms,
            },
            ("omission", "synonyms"),
            estimation,
        )
        self.quantities = bool(quantities)
        self.estimation = float(estimation)
        thresholds = tuple(
            float(t) for t in (self.THRESHOLDS if thresholds is None else thresholds)
        )
        if len(thresholds) != 3 or not (0 <= thresholds[0] < thresholds[1] < thresholds[2]):
            raise ValueError(f"thresholds must be 0 <= none < bare < much, got {thresholds}")
        missing = set(self.AXES) - set(grammar.axes)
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
        self._small = wording.degree_words(grammar, self.SMALL_DEGREES, wording.SMALL)
        self._large = wording.degree_words(grammar, self.LARGE_DEGREES, wording.LARGE)

    @classmethod
    def at_noise(
        cls, grammar, noise: float, rng: np.random.Generator, quantities: bool = False
    ) -> CrowdWorker:
        """The worker at one noise level of the experiments: ``perception = 0.05 noise`` m,
        ``threshold_spread = noise``, ``omission = noise / 2``, ``synonyms = min(1, 2 noise)``."""
        noise = float(noise)
        return cls(
            grammar,
            perception=0.05 * noise,
            threshold_spread=noise,
            omission=min(1.0, noise / 2),
            synonyms=min(1.0, 2 * noise),
            rng=rng,
            quantities=quantities,
        )

    # ------------------------------------------------------------- the body's
    def seen_axes(self, delta: np.ndarray) -> np.ndarray:
        """World displacements (last axis x, y[, z]) as the worker's axes (last axis)."""
        raise NotImplementedError

    def omit(self, levels: Sequence[int]) -> tuple[int, ...]:
        """The levels with one axis left out, with probability ``omission``."""
        return wording.omit_one_of_several(levels, self.omission, self.rng)

    def reordered(self, parts: list[str]) -> list[str]:
        """The parts of a phrase in another order (drawn)."""
        return [parts[i] for i in self.rng.permutation(len(parts))]

    # ------------------------------------------------------------------ seeing
    def perceive(self, first: ArrayLike, second: ArrayLike) -> np.ndarray:
        """The displacement on the worker's axes it sees between the two objects."""
        delta = np.asarray(second, dtype=float) - np.asarray(first, dtype=float)
        return perceived(self.seen_axes(delta), self.perception, self.rng)

    def _levels_seen(self, seen: np.ndarray) -> tuple[int, ...]:
        said = [int(np.sign(d)) * wording.level(abs(d), self.thresholds) for d in seen]
        return self.omit(said)

    def levels(self, first: ArrayLike, second: ArrayLike) -> tuple[int, ...]:
        """The signed levels on :attr:`AXES` the worker will put into words."""
        return self._levels_seen(self.perceive(first, second))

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
        seen = wording.seen_by_copies(self.seen_axes(delta), copies, relative, self.perception, rng)
        spread = np.ones(copies)
        if self.threshold_spread:
            spread = np.exp(self.threshold_spread * rng.standard_normal(copies))
        thresholds = [t * spread[:, None, None] for t in self.base_thresholds]
        said = np.sign(seen).astype(int) * wording.levels_of(np.abs(seen), thresholds)
        said = wording.omit_one_of_many(said, self.omission, rng, per_copy=True)
        return wording.in_grammar_axes(self.grammar, self.AXES, said)

    # ----------------------------------------------------------------- wording
    def _vary(self) -> bool:
        return bool(self.synonyms) and self.rng.random() < self.synonyms

    def _choose(self, words: Sequence[str]) -> str:
        return words[int(self.rng.integers(len(words)))] if self._vary() else words[0]

    def words(self, levels: Sequence[int]) -> str | None:
        """Signed levels on :attr:`AXES` as a phrase, or None when all are 0."""
        parts = []
        for axis, value in zip(self.AXES, levels):
            if value == 0:
                continue
            direction = self._choose(self.DIRECTION_WORDS[(axis, int(np.sign(value)))])
            if axis == self.COMPARATIVE_AXIS and self._vary():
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
            parts = self.reordered(parts)
        return wording.joined(parts)

    def raw(self, levels: Sequence[int]) -> tuple[int, ...]:
        """The levels in the grammar's axis order (what its parse of the words must give)."""
        return wording.in_grammar_order(self.grammar, self.AXES, levels)

    def describe(self, first: ArrayLike, second: ArrayLike) -> str | None:
        """How the object at ``second`` lies relative to the one at ``first``, in words."""
        if self.quantities:
            return self.measured(first, second)
        levels = self.levels(first, second)
        return wording.checked(self.grammar, self.words(levels), self.raw(levels))

    def measured(self, first: ArrayLike, second: ArrayLike) -> str | None:
        """How far the object at ``second`` lies from the one at ``first``, in centimetres on
        each axis worth a word (see the module docstring), or None with nothing to say."""
        seen = self.perceive(first, second)
        levels = self._levels_seen(seen)
        measures = dict(zip(self.grammar.axes, self.grammar.measures))
        parts, amounts = [], {}
        for index, (axis, value) in enumerate(zip(self.AXES, levels)):
            if value == 0:
                continue
            estimated = quantities.estimate(abs(seen[index]), self.estimation, self.rng)
            centimetres = quantities.round_nicely(100 * estimated)
            metres = min(centimetres / 100, measures[axis].maximum)
            sign = 1 if seen[index] > 0 else -1
            direction = self.DIRECTION_WORDS[(axis, sign)][0]
            parts.append(f"{quantities.number_text(metres * 100)} cm {direction}")
            amounts[axis] = sign * metres
        if not parts:
            return None
        if self.REORDERS_MEASURES and len(parts) > 1 and self._vary():
            parts = self.reordered(parts)
        return quantities.checked_measures(self.grammar, self.AXES, wording.joined(parts), amounts)
