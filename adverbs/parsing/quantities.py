"""Quantity tokens: where a phrase says a quantity ("4 cm", "by about half a second"), and the
token that stands for it.

The numeral reader (:mod:`adverbs.grammar.numerals`) finds each quantity over the pieces of the
text; a quantity wins over lexicon entries at the same place unless an entry there is longer
(so "wait a second" as an entry stays that entry). Its token is a degree word before or after
the direction, like "a bit", whose meaning is a :class:`~adverbs.language.meanings.Measure`;
"by 4 cm" only goes after it. A quantity of zero is refused later, with its column
(:mod:`adverbs.parsing.diagnostics`).
"""

from __future__ import annotations

from fractions import Fraction

from adverbs.grammar.lexicon import Entry
from adverbs.grammar.numerals import Quantity, read_quantity
from adverbs.language.categories import POST_DEGREE, Category
from adverbs.language.meanings import Measure

__all__ = ["QuantityReader", "PRE_DEGREE", "QUANTITY"]

PRE_DEGREE = Category.parse(r"(S\S)/(S\S)")
QUANTITY = "quantity"
"""The ``kind`` of a quantity's entries."""


class QuantityReader:
    """The quantities of one grammar: its unit words and the payloads of their tokens.

    Parameters
    ----------
    units : UnitTable
        The grammar's units and measured axes.
    pieces_of : callable
        ``pieces_of(word) -> list of pieces``, the tokenizer's own cut of a unit word.
    payload_of : callable
        ``payload_of(entries) -> payload`` for synthetic entries of a category set.
    """

    def __init__(self, units, pieces_of, payload_of) -> None:
        self.units = units
        self.words = {tuple(pieces_of(" ".join(w))): name for w, name in units.words.items()}
        self.longest = max((len(w) for w in self.words), default=0)
        self.unit_words = frozenset(piece for words in self.words for piece in words)
        self._payload_of = payload_of
        self._templates: dict[bool, tuple | None] = {}
        for after in (False, True):
            try:
                placeholder = Measure(Fraction(1), "", "", ())
                self._templates[after] = payload_of(self._entries(after, "", placeholder, 1))
            except KeyError:  # the grammar has no degree word of that kind to model it on
                self._templates[after] = None

    def __bool__(self) -> bool:
        return bool(self.words)

    @staticmethod
    def _entries(after: bool, text: str, meaning, column: int) -> tuple:
        categories = (POST_DEGREE,) if after else (PRE_DEGREE, POST_DEGREE)
        ordered = sorted(categories, key=str)
        return tuple(
            Entry((text,), category, meaning, ("<quantity>", 0), QUANTITY, column)
            for category in ordered
        )

    def spans(self, lowered, longest_entry) -> list[Quantity]:
        """The quantities of lower-case pieces, left to right; ``longest_entry(i)`` is the end of
        the longest lexicon entry (or filler) at piece ``i``, or ``i``."""
        found: list[Quantity] = []
        index = 0
        while index < len(lowered):
            quantity = read_quantity(lowered, index, self.words, self.longest)
            end = longest_entry(index)
            if (
                quantity is not None
                and quantity.end >= end
                # the unit is no part of a longer word ("m" of "m/s")
                and longest_entry(quantity.unit_at) <= quantity.end
            ):
                found.append(quantity)
                index = quantity.end
                continue
            index = end if end - index >= 2 else index + 1
        return found

    def payload(self, quantity: Quantity, text: str, pieces) -> tuple | None:
        """The payload of the token for ``quantity`` (pieces are ``(text, start, end)``)."""
        template = self._templates[quantity.after]
        if template is None:
            return None
        unit = self.units.units[quantity.unit]
        start, stop = pieces[quantity.start][1], pieces[quantity.end - 1][2]
        number_column = pieces[quantity.number_at][1] + 1
        unit_column = pieces[quantity.unit_at][1] + 1
        measure = Measure(
            Fraction(quantity.number) * unit.factor,
            unit.base,
            text[start:stop],
            self.units.measures,
            (number_column, unit_column),
        )
        entries = self._entries(quantity.after, text[start:stop], measure, start + 1)
        return template[:3] + (entries,) + template[4:]
