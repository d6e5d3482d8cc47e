"""The simulated person of the Ball-Throw experiment: Algorithm 1 of Spiegel & Konidaris
(2022), corrected, writing its judgement in words.

Algorithm 1 compares two executions ``τ`` (seen first) and ``τ'`` (seen second), with
``δτ = τ' - τ``, and gives each axis a level: 0 (nothing to say), 1 ("a little"), 2 (the bare
adverb) or 3 ("much"). The thresholds grow with the first execution's coordinates: a late or
high throw is judged less finely. For the time axis (``τ_0`` in [1, 4] s)::

    none  |δτ_0| <= 0.05 + 0.15 (4 - τ_0)
    much  |δτ_0| >  1.2  + 0.17 (4 - τ_0)
    bare  |δτ_0| >  0.6  + 0.15 (4 - τ_0)
    else  a little

and for the height axis (``τ_1`` in [-15, 15] m)::

    none  |δτ_1| <= 0.5 + 0.15 (τ_1 + 15)
    much  |δτ_1| >  12  + 0.17 (τ_1 + 15)
    bare  |δτ_1| >  6   + 0.15 (τ_1 + 15)
    else  a little

Errata fixed against the printed algorithm:

1. *The height's middle test.* The printed line ``|δτ_0| > 0.6 + 0.15(-τ_0 + 4)`` tests the
   *time* difference against the *time* thresholds inside the height branch, so the height's
   level depended on the time. It reads ``|δτ_1| > 6 + 0.15(τ_1 + 15)`` here, which sits
   between the height's own "none" (base 0.5) and "much" (base 12) thresholds.
2. *The time's sign.* The printed ``if δτ_0 >= 0 then y_adv <- -y_adv`` flips the *height*
   when the second throw is later; a later arrival means a slower throw, so it flips the
   *time* level: ``t_adv <- -t_adv``. Without the fix the time axis always said "faster" and
   the height's sign depended on the time.
3. *The height's comment.* The printed flip ``if δτ_1 <= 0 then y_adv <- -y_adv`` carries the
   comment "higher, not lower", but ``δτ_1 <= 0`` means the second throw is *lower* and the
   flip makes the level say so. The test is kept and the comment read as "lower, not
   higher". The levels are thus signed on the grammar's poles: ``+speed`` = "faster" (the
   second throw arrives earlier), ``+height`` = "higher".

"First" is the execution the thresholds are taken at: in a search, the execution just seen
(the target is "second"), in the training pairs the first of the pair.

The levels become words (``"a little faster and much higher"``) and every phrase this labeller
writes parses back through the ``ball-throw`` grammar to the levels it meant.

Noise (all zero by default, each a parameter):

- ``misjudge``: the person perceives ``δτ_i · exp(σ ε) + σ w_i ε'`` (``ε, ε'`` standard normal,
  ``w_i`` the axis's no-adverb width at the first execution), so differences near a threshold
  get the neighbouring level and tiny ones sometimes get the wrong sign;
- ``skip``: the probability of leaving out one of two axes that both deserve a word;
- ``synonyms``: the probability of saying a degree with another word of the same meaning
  ("slightly", "a lot") and of naming the axes in the other order.

*Quantities.* With ``quantities`` the person says how much instead of a degree word, on each
axis Algorithm 1 finds worth a word: "0.25 seconds sooner and 2.5 metres higher", each number
an estimate of the perceived difference off by ``estimation`` (Weber's law,
:mod:`adverbs.skills.labels.quantities`) and rounded as people round.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from adverbs.skills.labels.quantities import (
    WEBER,
    checked_measures,
    estimate,
    number_text,
    round_nicely,
)
from adverbs.skills.labels.wording import (
    LARGE,
    SMALL,
    check_noise,
    checked,
    degree_words,
    in_grammar_axes,
    in_grammar_order,
    level,
    levels_of,
    omit_one,
    omit_one_of_many,
    seen_by_copies,
)

AXES = ("speed", "height")
T_MAX = 4.0
Y_MIN = -15.0

# (none, bare, much) threshold bases and slopes per axis, from Algorithm 1 (corrected).
TIME_THRESHOLDS = ((0.05, 0.15), (0.6, 0.15), (1.2, 0.17))
HEIGHT_THRESHOLDS = ((0.5, 0.15), (6.0, 0.15), (12.0, 0.17))

SMALL_DEGREES = ("a little", "slightly", "a bit", "somewhat", "a tad", "a little bit")
LARGE_DEGREES = ("much", "a lot", "far", "way", "a great deal", "considerably")


def time_thresholds(t_first: float) -> tuple[float, float, float]:
    """The (none, bare, much) thresholds of ``|δt|`` when the first throw took ``t_first``."""
    reach = T_MAX - t_first
    (none, bare, much) = (base + slope * reach for base, slope in TIME_THRESHOLDS)
    return none, bare, much


def height_thresholds(y_first: float) -> tuple[float, float, float]:
    """The (none, bare, much) thresholds of ``|δy|`` when the first throw met the wall at
    ``y_first``.
    """
    reach = y_first - Y_MIN
    (none, bare, much) = (base + slope * reach for base, slope in HEIGHT_THRESHOLDS)
    return none, bare, much


def algorithm1(first: ArrayLike, second: ArrayLike) -> tuple[int, int]:
    """The corrected Algorithm 1: signed levels ``(speed, height)`` of ``second`` against ``first``.

    ``+speed`` means the second throw is faster (arrives earlier), ``+height`` that it is higher.
    """
    first, second = np.asarray(first, dtype=float), np.asarray(second, dtype=float)
    t_first, y_first = (float(v) for v in first)
    dt, dy = (float(b) - float(a) for a, b in zip(first, second))
    t_adv = level(abs(dt), time_thresholds(t_first))
    y_adv = level(abs(dy), height_thresholds(y_first))
    if dt >= 0.0:
        t_adv = -t_adv
    if dy <= 0.0:
        y_adv = -y_adv
    return t_adv, y_adv


def nothing_to_say(first: ArrayLike, second: ArrayLike) -> bool:
    """Whether every axis lies within Algorithm 1's no-adverb threshold."""
    return algorithm1(first, second) == (0, 0)


class BallThrowLabeller:
    """Algorithm 1 (corrected) as a person who speaks: ``describe(first, second)`` -> words.

    Parameters
    ----------
    grammar : adverbs grammar
        The ``ball-throw`` grammar (its ``poles`` name the words of each axis).
    misjudge, skip, synonyms : float
        Noise levels (see the module docstring); all 0 gives the noiseless Algorithm 1.
    rng : numpy.random.Generator, optional
        The source of the noise.
    quantities : bool
        Say quantities in seconds and metres rather than degree words.
    estimation : float
        The relative error of a quantity said (0.15: 15 %).
    """

    def __init__(
        self,
        grammar,
        misjudge: float = 0.0,
        skip: float = 0.0,
        synonyms: float = 0.0,
        rng: np.random.Generator | None = None,
        quantities: bool = False,
        estimation: float = WEBER,
    ) -> None:
        check_noise(
            {"misjudge": misjudge, "skip": skip, "synonyms": synonyms},
            ("skip", "synonyms"),
            estimation,
        )
        self.quantities = bool(quantities)
        self.estimation = float(estimation)
        self.grammar = grammar
        self.misjudge = float(misjudge)
        self.skip = float(skip)
        self.synonyms = float(synonyms)
        self.rng = rng if rng is not None else np.random.default_rng(0)
        missing = set(AXES) - set(grammar.axes)
        if missing:
            raise ValueError(f"grammar {grammar.name!r} has no axis {sorted(missing)}")
        self._small = degree_words(grammar, SMALL_DEGREES, SMALL)
        self._large = degree_words(grammar, LARGE_DEGREES, LARGE)

    def perceive(self, first: ArrayLike, second: ArrayLike) -> np.ndarray:
        """The second execution as the person perceives it relative to the first."""
        first = np.asarray(first, dtype=float)
        second = np.asarray(second, dtype=float)
        if self.misjudge == 0.0:
            return second
        widths = np.array([time_thresholds(first[0])[0], height_thresholds(first[1])[0]])
        delta = second - first
        sigma = self.misjudge
        noisy = delta * np.exp(
            sigma * self.rng.standard_normal(2)
        ) + sigma * widths * self.rng.standard_normal(2)
        return first + noisy

    def levels(self, first: ArrayLike, second: ArrayLike) -> tuple[int, int]:
        """The signed (speed, height) levels the person will put into words."""
        return omit_one(algorithm1(first, self.perceive(first, second)), self.skip, self.rng)

    def sample_levels(
        self, first: ArrayLike, seconds: np.ndarray, copies: int, rng: np.random.Generator
    ) -> np.ndarray:
        """What ``copies`` independent draws of this person's noise make of each of
        ``seconds`` seen after ``first``: signed levels of shape ``(copies, m, axes)`` in the
        grammar's axis order. The noise model of :meth:`levels`, vectorised, each copy's draw
        shared by every one of ``seconds`` (:func:`~adverbs.skills.labels.wording.seen_by_copies`;
        ``rng`` is the caller's, this person's own stream is left alone)."""
        first = np.asarray(first, dtype=float)
        delta = np.atleast_2d(np.asarray(seconds, dtype=float)) - first
        widths = np.array([time_thresholds(first[0])[0], height_thresholds(first[1])[0]])
        sigma = self.misjudge
        perceived = seen_by_copies(delta, copies, sigma, sigma * widths, rng)
        t_adv = levels_of(np.abs(perceived[..., 0]), time_thresholds(first[0]))
        y_adv = levels_of(np.abs(perceived[..., 1]), height_thresholds(first[1]))
        t_adv = np.where(perceived[..., 0] >= 0.0, -t_adv, t_adv)
        y_adv = np.where(perceived[..., 1] <= 0.0, -y_adv, y_adv)
        said = omit_one_of_many(np.stack([t_adv, y_adv], axis=-1), self.skip, rng, per_copy=True)
        return in_grammar_axes(self.grammar, AXES, said)

    def words(self, levels: tuple[int, int]) -> str | None:
        """Put signed (speed, height) levels into a phrase, or None when both are 0."""
        parts = []
        for axis, value in zip(AXES, levels):
            if value == 0:
                continue
            positive, negative = self.grammar.poles[axis]
            pole = positive if value > 0 else negative
            magnitude = abs(value)
            vary = self.synonyms and self.rng.random() < self.synonyms
            if magnitude == 2:
                parts.append(pole)
            else:
                choices = self._small if magnitude == 1 else self._large
                word = choices[self.rng.integers(len(choices))] if vary else choices[0]
                parts.append(f"{word} {pole}")
        if not parts:
            return None
        if len(parts) == 2 and self.synonyms and self.rng.random() < self.synonyms / 2:
            parts.reverse()
        return " and ".join(parts)

    def describe(self, first: ArrayLike, second: ArrayLike) -> str | None:
        """How ``second`` lies relative to ``first``, in words, or None with nothing to say.

        The phrase has been through the grammar, which reads it as the levels meant.
        """
        if self.quantities:
            return self.measured(first, second)
        levels = self.levels(first, second)
        return checked(self.grammar, self.words(levels), self.raw(levels))

    def measured(self, first: ArrayLike, second: ArrayLike) -> str | None:
        """How ``second`` lies relative to ``first`` in seconds and metres (see the module
        docstring), or None with nothing to say."""
        start = np.asarray(first, dtype=float)
        seen = self.perceive(start, second)
        levels = omit_one(algorithm1(start, list(seen)), self.skip, self.rng)
        delta = seen - start
        measures = dict(zip(self.grammar.axes, self.grammar.measures))
        parts, amounts = [], {}
        for index, (axis, said_level) in enumerate(zip(AXES, levels)):
            if said_level == 0:
                continue
            measure = measures[axis]
            said = round_nicely(estimate(abs(delta[index]), self.estimation, self.rng))
            said = min(said, measure.maximum)
            unit = "seconds" if axis == "speed" else "metres"
            if axis == "speed":  # a later arrival is slower
                word = "later" if delta[index] > 0 else "sooner"
                amounts[axis] = -said if delta[index] > 0 else said
            else:
                word = "higher" if delta[index] > 0 else "lower"
                amounts[axis] = said if delta[index] > 0 else -said
            parts.append(f"{number_text(said)} {unit} {word}")
        if not parts:
            return None
        return checked_measures(self.grammar, AXES, " and ".join(parts), amounts)

    def raw(self, levels: tuple[int, int]) -> tuple[int, ...]:
        """The levels in the grammar's axis order (what its parse of the words should give)."""
        return in_grammar_order(self.grammar, AXES, levels)
