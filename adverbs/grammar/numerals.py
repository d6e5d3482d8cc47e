"""Reading a quantity off the words of a phrase: a number, a unit, and the words around them.

A quantity is one token, as a number is in any lexer: an open class the lexicon cannot list.
It reads, over lower-case pieces of text (runs of letters, runs of digits, single signs)::

    [by] [about | around | roughly | approximately | ~ | like | nearly | almost | ...]
    NUMBER UNIT [and a half]

where NUMBER is digits (``4``, ``2.5``, ``1/4``, a range ``3-4``, ``3 to 4`` or ``3 or 4``
giving its middle), number words (``two``, ``twenty five``, ``a``, ``an``, ``a couple of``,
``a few``, ``one and a half``), or a fraction of one (``half a``, ``a quarter of a``, ``three
quarters of an``, ``a half``); UNIT is a word a grammar declares (:mod:`adverbs.grammar.units`).
"by" makes the quantity one that follows its direction ("to the right by 4 cm"). The reader
never guesses: without a unit word right after the number there is no quantity.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

__all__ = ["Quantity", "read_quantity", "NUMBER_WORDS", "starts_a_number"]

ONES = {
    "zero": 0, "one": 1, "two": 2, "three": 3, "four": 4, "five": 5, "six": 6, "seven": 7,
    "eight": 8, "nine": 9, "ten": 10, "eleven": 11, "twelve": 12, "thirteen": 13,
    "fourteen": 14, "fifteen": 15, "sixteen": 16, "seventeen": 17, "eighteen": 18,
    "nineteen": 19,
}  # fmt: skip
TENS = {
    "twenty": 20, "thirty": 30, "forty": 40, "fifty": 50, "sixty": 60, "seventy": 70,
    "eighty": 80, "ninety": 90,
}  # fmt: skip
PARTS = {
    "half": Fraction(1, 2), "halves": Fraction(1, 2), "quarter": Fraction(1, 4),
    "quarters": Fraction(1, 4), "third": Fraction(1, 3), "thirds": Fraction(1, 3),
    "fifth": Fraction(1, 5), "fifths": Fraction(1, 5), "tenth": Fraction(1, 10),
    "tenths": Fraction(1, 10),
}  # fmt: skip
APPROXIMATE = (
    ("about",), ("around",), ("roughly",), ("approximately",), ("approx",), ("approx", "."),
    ("~",), ("like",), ("nearly",), ("almost",), ("maybe",), ("perhaps",), ("some",),
    ("just", "under"), ("just", "over"), ("a", "good"), ("close", "to"), ("something", "like"),
    ("circa",), ("ca", "."), ("just",), ("only",), ("exactly",), ("precisely",),
)  # fmt: skip
RANGE = ("-", "to", "or", "–")
NUMBER_WORDS = frozenset(ONES) | frozenset(TENS) | frozenset(PARTS) | {"hundred", "couple", "few"}


@dataclass(frozen=True)
class Quantity:
    """A quantity read from pieces ``start`` to ``end``: ``number`` of ``unit`` (the unit's
    name); ``number_at`` and ``unit_at`` are the pieces where they begin; ``after`` says the
    quantity follows its direction ("by 4 cm")."""

    start: int
    end: int
    number: Fraction
    unit: str
    number_at: int
    unit_at: int
    after: bool = False


def _match(pieces, at: int, options) -> int:
    """The length of the longest of ``options`` (tuples of pieces) at ``at``, or 0."""
    best = 0
    for option in options:
        if tuple(pieces[at : at + len(option)]) == option and len(option) > best:
            best = len(option)
    return best


def _digits(pieces, at: int):
    """``(value, next)`` for digits at ``at``: an integer, a decimal, a fraction."""
    if at >= len(pieces) or not pieces[at].isdigit():
        return None
    value, at = Fraction(int(pieces[at])), at + 1
    if at + 1 < len(pieces) and pieces[at] == "." and pieces[at + 1].isdigit():
        value, at = Fraction(f"{int(value)}.{pieces[at + 1]}"), at + 2
    elif at + 1 < len(pieces) and pieces[at] == "/" and pieces[at + 1].isdigit():
        if int(pieces[at + 1]) == 0:
            return None
        value, at = value / int(pieces[at + 1]), at + 2
    return value, at


def _words(pieces, at: int):
    """``(value, next)`` for a whole number in words at ``at`` ("twenty five", "a hundred")."""
    if at >= len(pieces):
        return None
    word = pieces[at]
    if word in ("a", "an") and at + 1 < len(pieces) and pieces[at + 1] == "hundred":
        return Fraction(100), at + 2
    if word in TENS:
        value, at = TENS[word], at + 1
        step = at + 1 if at < len(pieces) and pieces[at] == "-" else at
        if step < len(pieces) and pieces[step] in ONES and 0 < ONES[pieces[step]] < 10:
            value, at = value + ONES[pieces[step]], step + 1
        return Fraction(value), at
    if word in ONES:
        value, at = ONES[word], at + 1
        if at < len(pieces) and pieces[at] == "hundred":
            value, at = value * 100, at + 1
        return Fraction(value), at
    return None


def _number(pieces, at: int):
    """``(value, next)`` for the number at ``at``, before its unit."""
    for read in (_digits, _words):
        found = read(pieces, at)
        if found is not None:
            value, at = found
            if at + 1 < len(pieces) and pieces[at] in RANGE:
                other = read(pieces, at + 1)
                if other is not None and other[0] > value:
                    value, at = (value + other[0]) / 2, other[1]
            if tuple(pieces[at : at + 3]) in (("and", "a", "half"), ("and", "a", "quarter")):
                value, at = value + PARTS[pieces[at + 2]], at + 3
            if at < len(pieces) and pieces[at] in PARTS and value >= 1:
                # "three quarters (of a)"
                value, at = value * PARTS[pieces[at]], at + 1
                at += _of_a(pieces, at)
            return value, at
    word = pieces[at] if at < len(pieces) else ""
    article = word in ("a", "an")
    head = pieces[at + 1] if article and at + 1 < len(pieces) else word
    start = at + 1 if article else at
    if head in PARTS:
        return PARTS[head], start + 1 + _of_a(pieces, start + 1)
    if head == "couple":
        return Fraction(2), start + 1 + (start + 1 < len(pieces) and pieces[start + 1] == "of")
    if head == "few" and article:
        return Fraction(3), start + 1
    if article:
        return Fraction(1), at + 1
    return None


def _of_a(pieces, at: int) -> int:
    """How many pieces "of a", "of an", "a" or "an" take at ``at`` (after a fraction word)."""
    if tuple(pieces[at : at + 2]) in (("of", "a"), ("of", "an")):
        return 2
    if at < len(pieces) and pieces[at] in ("a", "an"):
        return 1
    return 0


def starts_a_number(piece: str) -> bool:
    """Whether a piece may begin a number (digits or a number word)."""
    return piece.isdigit() or piece in NUMBER_WORDS or piece in ("a", "an")


def read_quantity(pieces, start: int, units: dict, longest: int = 1) -> Quantity | None:
    """The quantity that begins at piece ``start`` of lower-case ``pieces``, or ``None``.

    ``units`` maps unit words (tuples of pieces) to unit names; ``longest`` is the most pieces
    a unit word has.
    """
    if not units:
        return None
    at, after = start, False
    if at < len(pieces) and pieces[at] == "by":
        at, after = at + 1, True
    while True:
        skip = _match(pieces, at, APPROXIMATE)
        if not skip or at + skip >= len(pieces):
            break
        # An approximator only counts before a number ("just a little" is a degree word).
        if _number(pieces, at + skip) is None:
            break
        at += skip
    found = _number(pieces, at)
    if found is None:
        return None
    number_at = at
    value, at = found
    for size in range(min(longest, len(pieces) - at), 0, -1):
        unit = units.get(tuple(pieces[at : at + size]))
        if unit is not None:
            end = at + size
            if tuple(pieces[end : end + 3]) == ("and", "a", "half") and value == 1:
                value, end = value + Fraction(1, 2), end + 3
            return Quantity(start, end, value, unit, number_at, at, after)
    return None
