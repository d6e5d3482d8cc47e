"""Canonical phrases for raw vectors: the words a grammar would print for ``(1, -3)``."""

from __future__ import annotations

from fractions import Fraction

from adverbs.errors import AdverbError
from adverbs.language.categories import ADVERB

__all__ = ["RealiseError", "realise"]


class RealiseError(AdverbError, ValueError):
    """A raw vector that no canonical phrase realises."""


def realise(grammar, raw) -> str:
    """A canonical phrase whose raw vector is ``raw`` (ints in -3..3 per axis, not all 0)."""
    values = list(raw)
    if len(values) != len(grammar.axes):
        raise RealiseError(
            f"expected {len(grammar.axes)} values (axes {', '.join(grammar.axes)}), "
            f"got {len(values)}"
        )
    if any(isinstance(v, bool) or int(v) != v or not -3 <= v <= 3 for v in values) or not any(
        values
    ):
        raise RealiseError(f"each value must be an integer in -3..3 and not all zero, got {values}")
    small = _degree_word(grammar, Fraction(1, 2))
    large = _degree_word(grammar, Fraction(3, 2))
    parts = []
    for axis, value in zip(grammar.axes, values):
        if not value:
            continue
        positive, negative = grammar.poles[axis]
        word = positive if value > 0 else negative
        degree = {1: small, 2: None, 3: large}[abs(int(value))]
        parts.append(f"{degree} {word}" if degree else word)
    return " and ".join(parts)


def _degree_word(grammar, value: Fraction) -> str:
    for entry in grammar.lexicon:
        if (
            entry.kind == "degree"
            and entry.meaning.value == value
            and not entry.meaning.comparative
            and entry.category == ADVERB / ADVERB
        ):
            return entry.text
    raise RealiseError(f"the grammar has no degree word of scale {value}")
