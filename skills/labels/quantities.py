"""How a simulated person says a difference as a quantity: "about 12 cm to the left".

A person who can see the scene estimates a distance with an error that grows with it (Weber's
law: about 10-20 % of the distance), and says a round number. The estimate here is the
perceived magnitude times ``exp(fraction · N(0, 1))`` (``fraction`` 0.15 by default: a 15 %
error), and the number said is rounded to half of its leading power of ten (0.037 -> 0.035,
12 -> 10, 1.3 -> 1.5).
"""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np

from adverbs.skills.labels.wording import in_grammar_order

__all__ = [
    "WEBER",
    "estimate",
    "round_nicely",
    "number_text",
    "checked_quantities",
    "checked_measures",
]

WEBER = 0.15
"""A person's relative error in estimating a distance or a duration they saw."""


def estimate(magnitude: float, fraction: float, rng: np.random.Generator) -> float:
    """A person's estimate of ``magnitude``: off by a factor ``exp(fraction · N(0, 1))``."""
    if fraction <= 0:
        return float(magnitude)
    return float(magnitude) * math.exp(fraction * rng.standard_normal())


def round_nicely(value: float) -> Fraction:
    """``value`` (positive) rounded to half of its leading power of ten, as a person says it."""
    if value <= 0:
        raise ValueError(f"a quantity to round must be positive, got {value}")
    step = Fraction(10) ** math.floor(math.log10(value)) / 2
    return max(step, round(Fraction(value) / step) * step)


def number_text(value: Fraction) -> str:
    """A rounded number as a person writes it: ``10``, ``3.5``, ``0.25``."""
    if value.denominator == 1:
        return str(value.numerator)
    return f"{float(value):.6g}"


def checked_quantities(grammar, phrase, raw, amounts):
    """``phrase`` after putting it through ``grammar``, which must read it as ``raw`` with
    ``amounts`` (what the person meant); a phrase that means anything else is a bug in the
    person's wording and raises ``RuntimeError``."""
    if phrase is None:
        return None
    reading = grammar.parse(phrase)
    read = tuple(None if a is None else Fraction(a) for a in reading.amounts)
    meant = tuple(None if a is None else Fraction(a) for a in amounts)
    if tuple(int(v) for v in reading.raw) != tuple(raw) or read != meant:
        raise RuntimeError(
            f"the phrase {phrase!r} reads as {reading.meaning}, not {tuple(raw)} with {meant}"
        )
    return phrase


def checked_measures(grammar, axes, phrase, amounts):
    """:func:`checked_quantities` for a phrase that says the signed ``amounts`` (axis name ->
    the quantity said) on some of ``axes``: each of them must read as the bare adverb of its
    sign, carrying its amount, and every other axis as nothing."""
    signs = [2 * (1 if amounts[axis] > 0 else -1) if axis in amounts else 0 for axis in axes]
    meant = [amounts.get(axis) for axis in grammar.axes]
    return checked_quantities(grammar, phrase, in_grammar_order(grammar, axes, signs), meant)
