r"""The reference parser's own reading of a text into lexicon items, by the rules of the language.

Lower case, commas as words of their own, trailing punctuation dropped; a quantity (a number and
a unit the grammar declares, read by :mod:`adverbs.grammar.numerals`) is one item unless a
longer entry starts where it does; the longest entry or filler first (the load-time check of
:mod:`adverbs.grammar.overlaps` makes sure no entry on its own hides another reading); then
the filler rules: a filler goes, and so does punctuation between it and the phrase at the
start or end; a coordinator right after leading fillers goes; a comma before a coordinator, a
contrast or a repair marker goes; a verb after a coordinator goes; repair markers that open
the phrase go (but a bare "no" before a direction, which is negation); markers in a row are
the last of them, and a comma after one goes. A degree word with nothing to modify takes the
elided last step (:mod:`adverbs.parsing.ellipsis` states the rule; this is its own copy).
"""

from __future__ import annotations

import re
from fractions import Fraction

from adverbs.grammar.numerals import read_quantity
from adverbs.language.categories import (
    BACKWARD,
    CONJ,
    CONTRAST,
    FORWARD,
    POST_DEGREE,
    REPAIR,
    Category,
    Functor,
    S,
    is_adverb,
)
from adverbs.language.meanings import ELIDED, Measure
from adverbs.parsing.pieces import pauses_as_commas

FILLER = "filler"
TRAILING = "trailing"
"""The item of a punctuation mark inside a phrase: dropped after the fillers and repair markers
that open it ("ok! a bit left"), and anywhere else no reading."""
PRE = Category.parse(r"(S\S)/(S\S)")
STEP_CATEGORIES = (Category.parse(r"S\S"), Category.parse(r"(S\S)[p]"))
_SPLIT = re.compile(r"\d+|[^\W\d_]+|_+|[^\w\s]")


class Item(tuple):
    """The entries one word (or several) stand for; a tuple of objects with ``words``,
    ``category`` and ``meaning``."""


class _Synthetic:
    __slots__ = ("words", "category", "meaning")

    def __init__(self, words, category, meaning):
        self.words, self.category, self.meaning = words, category, meaning


def spaced_words(text: str, trailing=()) -> tuple[str, ...]:
    """Lower-case words, commas and punctuation marks split off."""
    # An ellipsis between words is a pause, read as a comma.
    spaced = pauses_as_commas(text.lower()).replace(",", " , ")
    for mark in trailing:
        if mark != ",":
            spaced = spaced.replace(mark, f" {mark} ")
    return tuple(spaced.split())


def canonical_words(text: str, trailing=()) -> tuple[str, ...]:
    """Lower-case words, commas split off, trailing punctuation removed."""
    words = list(spaced_words(text, trailing))
    while words and words[-1] in trailing:
        words.pop()
    return tuple(words)


def quantities(words, grammar) -> dict[int, tuple[int, Item]]:
    """Quantities among ``words``: start word -> (end word, item)."""
    units = getattr(grammar, "units", None)
    if not units:
        return {}
    pieces, owner = [], []
    for index, word in enumerate(words):
        for piece in _SPLIT.findall(word):
            pieces.append(piece)
            owner.append(index)
    unit_words = {tuple(_SPLIT.findall(" ".join(w))): name for w, name in units.words.items()}
    longest = max((len(w) for w in unit_words), default=1)
    found: dict[int, tuple[int, Item]] = {}
    for start in range(len(pieces)):
        if start and owner[start - 1] == owner[start]:
            continue  # a quantity starts at a word
        quantity = read_quantity(pieces, start, unit_words, longest)
        if quantity is None:
            continue
        end = quantity.end
        if end < len(pieces) and owner[end] == owner[end - 1]:
            continue  # and ends at one
        unit = units.units[quantity.unit]
        measure = Measure(
            Fraction(quantity.number) * unit.factor,
            unit.base,
            " ".join(words[owner[start] : owner[end - 1] + 1]),
            units.measures,
        )
        categories = (POST_DEGREE,) if quantity.after else (PRE, POST_DEGREE)
        item = Item(_Synthetic((measure.text,), c, measure) for c in categories)
        found[owner[start]] = (owner[end - 1] + 1, item)
    return found


def segmentation(words, items: dict, longest: int, grammar):
    """Items covering the words: the cut that leaves the fewest words over, the longest item
    first among equal cuts (a quantity counts as one); ``None`` if a word is left over."""
    numbers = quantities(words, grammar)
    n = len(words)
    best: dict[int, tuple[int, list]] = {n: (0, [])}
    for start in range(n - 1, -1, -1):
        options: list[tuple[int, float, object]] = [(best[start + 1][0] + 1, -(start + 1), None)]
        for stop in range(start + 1, min(n, start + longest) + 1):
            if words[start:stop] in items:
                options.append((best[stop][0], -stop, items[words[start:stop]]))
        if start in numbers:
            stop, item = numbers[start]
            entry_stop = max((-o[1] for o in options[1:]), default=start)
            if stop >= entry_stop:
                options = [(best[stop][0], -stop - 0.5, item)]
        left, rank, chosen = min(options, key=lambda option: option[:2])
        stop = int(-rank)
        best[start] = (left, [chosen] + best[stop][1])
    left, found = best[0]
    return None if left else found


def role(item, refused) -> object:
    if item in (FILLER, TRAILING):
        return item
    categories = [e.category for e in item]
    words = tuple(" ".join(item[0].words).replace(",", " , ").split())
    if len(words) == 1 and not words[0].isalnum() and CONJ in categories:
        return ","
    if CONTRAST in categories:
        return CONTRAST
    if REPAIR in categories:
        return "no" if words in refused else "repair"
    if S in categories:
        return S
    return CONJ if CONJ in categories else "other"


def without_fillers(items, refused):
    roles = [role(item, refused) for item in items]
    start, stop, dropped = 0, len(items), False

    def opening(index: int) -> bool:
        return roles[index] in (FILLER, "repair") or (
            roles[index] == "no" and index + 1 < stop and roles[index + 1] == ","
        )

    while start < stop and opening(start):
        while start < stop and opening(start):
            start, dropped = start + 1, True
        while start < stop and roles[start] in (",", TRAILING):
            start += 1
    if dropped and start < stop and roles[start] == CONJ:
        start += 1
    while stop > start and roles[stop - 1] == FILLER:
        while stop > start and roles[stop - 1] == FILLER:
            stop -= 1
        while stop > start and roles[stop - 1] in (",", TRAILING):
            stop -= 1
    kept: list[int] = []
    markers = ("repair", "no")
    for index in range(start, stop):
        if roles[index] == FILLER:
            continue
        if kept and roles[kept[-1]] == "," and roles[index] in (",", CONJ, CONTRAST, *markers):
            kept[-1] = index
            continue
        if kept and roles[kept[-1]] in markers and roles[index] in (",", *markers):
            if roles[index] != ",":
                kept[-1] = index
            continue
        if kept and roles[index] == S and roles[kept[-1]] in (",", CONJ):
            continue
        kept.append(index)
    return [items[i] for i in kept], [roles[i] for i in kept]


def _degree(entry, slash) -> bool:
    category = entry.category
    return (
        isinstance(category, Functor)
        and category.slash == slash
        and is_adverb(category.argument)
        and (is_adverb(category.result) or category.result == category.argument)
    )


def with_elided_step(items, roles):
    """The items with the elided last step put in where a degree word has nothing to modify,
    or ``None`` when there is no such place."""
    step = Item(_Synthetic(("(the last step)",), c, ELIDED) for c in STEP_CATEGORIES)
    joiners = (",", CONJ, CONTRAST, "repair", "no")
    out: list = []
    placed = False
    for index, item in enumerate(items):
        before = out[-1] if out else None
        functors = all(isinstance(e.category, Functor) for e in item)
        looks_after = functors and any(_degree(e, FORWARD) for e in item)
        only_before = all(_degree(e, BACKWARD) for e in item)
        before_role = None if before is None else ("step" if before is step else role(before, ()))
        if only_before and (before_role is None or before_role in (*joiners, S)):
            out.append(step)
            placed = True
        out.append(item)
        following = roles[index + 1] if index + 1 < len(items) else None
        if looks_after and (following is None or following in joiners):
            out.append(step)
            placed = True
    return out if placed else None


def directed(items) -> bool:
    """Whether any item is an adverb of some kind (a direction, a description, a reference)."""
    return any(is_adverb(e.category) for item in items for e in item)
