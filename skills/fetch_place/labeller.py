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

Noise, each a parameter (all zero gives the noiseless worker above), as Fetch Slide's worker
(both are :class:`adverbs.skills.labels.crowd.CrowdWorker`):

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

import numpy as np

from adverbs.skills.fetch_place.views import place_axes
from adverbs.skills.labels import crowd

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


class CrowdWorker(crowd.CrowdWorker):
    """A simulated crowd worker: ``describe(first, second)`` -> a phrase or None, with the
    parameters of :class:`adverbs.skills.labels.crowd.CrowdWorker` (the ``grammar`` is
    ``fetch-place``'s, the ``thresholds`` by default :data:`THRESHOLDS`).

    It sees a displacement on (height, side, reach) as :func:`place_axes` does, may say the
    side as a comparative ("more to the left"), and names the axes said in any order.
    """

    AXES = AXES
    THRESHOLDS = THRESHOLDS
    SMALL_DEGREES = SMALL_DEGREES
    LARGE_DEGREES = LARGE_DEGREES
    DIRECTION_WORDS = DIRECTION_WORDS
    COMPARATIVE_AXIS = "side"

    def seen_axes(self, delta: np.ndarray) -> np.ndarray:
        """The (up, right, further) displacement the worker sees for a world ``delta``."""
        return place_axes(delta)
