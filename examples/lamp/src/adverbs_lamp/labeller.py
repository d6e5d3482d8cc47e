"""A simulated person who looks at two lamps and says how the second's light differs.

On each axis the difference, as a fraction of the task space's range, gets a level against the
thresholds (5 %, 20 %, 40 %): nothing to say, "a little", the bare adverb, "much"
(:func:`adverbs.skills.labels.wording.level`). Brightness is said as "brighter"/"dimmer"; a lower
colour temperature is "warmer". Noise ``σ``: the person misjudges each difference by a factor
``exp(σ ε)`` plus ``σ`` times the no-word width, and with probability ``σ / 2`` leaves out one
of two axes that both deserve a word.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from adverbs.skills.labels.wording import (
    LARGE,
    SMALL,
    checked,
    degree_words,
    in_grammar_order,
    level,
    omit_one,
)
from adverbs_lamp.skill import TASK_SPACE

THRESHOLDS = (0.05, 0.20, 0.40)
"""(none, bare, much) as fractions of each axis's range."""


def levels(first: Sequence[float], second: Sequence[float]) -> tuple[int, int]:
    """Signed (brightness, warmth) levels of ``second`` against ``first``."""
    delta = (np.asarray(second, dtype=float) - np.asarray(first, dtype=float)) / TASK_SPACE.span
    brightness = level(abs(delta[0]), THRESHOLDS) * (1 if delta[0] > 0 else -1)
    warmth = level(abs(delta[1]), THRESHOLDS) * (1 if delta[1] < 0 else -1)
    return brightness, warmth


class LampLabeller:
    """``describe(first, second)``: the phrase, or ``None`` when the lights look the same."""

    def __init__(self, grammar, noise: float = 0.0, rng: np.random.Generator | None = None):
        self.grammar = grammar
        self.noise = float(noise)
        self.rng = rng if rng is not None else np.random.default_rng(0)
        self._small = degree_words(grammar, ("a little", "slightly"), SMALL)[0]
        self._large = degree_words(grammar, ("much", "a lot"), LARGE)[0]

    def describe(self, first: Sequence[float], second: Sequence[float]) -> str | None:
        first = np.asarray(first, dtype=float)
        second = np.asarray(second, dtype=float)
        if self.noise:
            widths = THRESHOLDS[0] * TASK_SPACE.span
            delta = second - first
            second = first + (
                delta * np.exp(self.noise * self.rng.standard_normal(2))
                + self.noise * widths * self.rng.standard_normal(2)
            )
        said = omit_one(levels(first, second), min(1.0, self.noise / 2), self.rng)
        parts = []
        for axis, value in zip(("brightness", "warmth"), said):
            if value:
                pole = self.grammar.poles[axis][0 if value > 0 else 1]
                degree = {1: self._small + " ", 2: "", 3: self._large + " "}[abs(value)]
                parts.append(degree + pole)
        phrase = " and ".join(parts) or None
        return checked(
            self.grammar, phrase, in_grammar_order(self.grammar, ("brightness", "warmth"), said)
        )
