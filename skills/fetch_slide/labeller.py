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

Noise, each a parameter (all zero gives the noiseless worker above; the machinery is
:class:`adverbs.skills.labels.crowd.CrowdWorker`'s, shared with Fetch Place):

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
from adverbs.skills.labels import crowd
from adverbs.skills.labels.wording import level, omit_one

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


class CrowdWorker(crowd.CrowdWorker):
    """A simulated crowd worker: ``describe(first, second)`` -> a phrase or None, with the
    parameters of :class:`adverbs.skills.labels.crowd.CrowdWorker` (the ``grammar`` is
    ``fetch-slide``'s, the ``thresholds`` by default :data:`THRESHOLDS`).

    It sees a displacement on (vertical, horizontal) as the pictures show it
    (:func:`picture_axes`), may say the horizontal as a comparative ("more to the left"), leaves
    out either axis on a coin's toss, names the two the other way round in words and always in
    the same order in centimetres.
    """

    AXES = AXES
    THRESHOLDS = THRESHOLDS
    SMALL_DEGREES = SMALL_DEGREES
    LARGE_DEGREES = LARGE_DEGREES
    DIRECTION_WORDS = DIRECTION_WORDS
    COMPARATIVE_AXIS = "horizontal"
    REORDERS_MEASURES = False

    def seen_axes(self, delta: np.ndarray) -> np.ndarray:
        """The (up, right) displacement the worker sees for a world ``delta``."""
        return picture_axes(delta[..., :2])

    def omit(self, levels: Sequence[int]) -> tuple[int, ...]:
        first, second = levels
        return omit_one((first, second), self.omission, self.rng)

    def reordered(self, parts: list[str]) -> list[str]:
        return parts[::-1]
