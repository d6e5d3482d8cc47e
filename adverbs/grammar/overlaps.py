"""A load-time check: no multiword entry may hide a reading its words have as other entries.

The tokenizer takes the longest match, so "a lot harder" as one entry would hide the reading
of "a lot" + "harder". A multiword entry is refused when its words, cut into two or more other
entries, combine by the combinators into a sign (category and meaning) that the entry itself
does not have; a cut that gives one of the entry's own signs ("too" + "far" = "too far") hides
nothing. The check is a chart over the entry's words, polynomial in their number, so many
overlapping entries ("go", "go go", ... with 24 words) load at once.
"""

from __future__ import annotations

from adverbs.errors import GrammarFileError
from adverbs.language.combinators import COMBINATORS
from adverbs.language.meanings import Previous
from adverbs.language.semantics import MeaningError, Scale, Shift


def _key(sign):
    """A sign with its meaning in lowest terms, so equal displacements compare equal; a
    reference to the last step compares as what it means without one."""
    category, meaning = sign
    if isinstance(meaning, Previous):
        meaning = meaning.fallback
    if isinstance(meaning, Shift):
        return category, meaning.raw
    if isinstance(meaning, Scale):
        return category, meaning.value
    return category, meaning


def _combined(combinator, parts, coordinable):
    if any(isinstance(sign[1], Previous) for sign, _ in parts):
        # A reference to the last step means nothing before a phrase is said after one.
        return None
    category = combinator.categories(tuple(sign[0] for sign, _ in parts), coordinable)
    if category is None:
        return None
    try:
        meaning = combinator.meaning(tuple(sign[1] for sign, _ in parts), category)
    except MeaningError:
        return None
    return (category, meaning), tuple(entry for _, used in parts for entry in used)


class _Chart:
    """Signs of word sequences, memoised by the words themselves: overlapping entries share
    their sub-sequences."""

    def __init__(self, by_words, coordinable):
        self.by_words, self.coordinable = by_words, coordinable
        self.combined: dict[tuple[str, ...], dict] = {}
        self.every: dict[tuple[str, ...], dict] = {}

    def all_signs(self, words) -> dict:
        """Every sign of ``words``: its own entries and those built from parts."""
        if words not in self.every:
            cell = {(e.category, e.meaning): (e,) for e in self.by_words.get(words, ())}
            for sign, used in self.from_parts(words).items():
                cell.setdefault(sign, used)
            self.every[words] = cell
        return self.every[words]

    def from_parts(self, words) -> dict:
        """Signs of ``words`` built from two or more entries, each with the entries used."""
        if words in self.combined:
            return self.combined[words]
        cell: dict = {}
        n = len(words)
        for combinator in COMBINATORS:
            for bounds in _cuts(0, n, combinator.arity):
                cells = [self.all_signs(words[a:b]) for a, b in zip(bounds, bounds[1:])]
                if not all(cells):
                    continue
                for parts in _product(cells):
                    found = _combined(combinator, parts, self.coordinable)
                    if found is not None:
                        cell.setdefault(*found)
        self.combined[words] = cell
        return cell


def _cuts(start: int, stop: int, parts: int):
    if parts == 1:
        yield (start, stop)
        return
    for cut in range(start + 1, stop - parts + 2):
        for rest in _cuts(cut, stop, parts - 1):
            yield (start, *rest)


def _product(cells):
    if not cells:
        yield ()
        return
    for item in cells[0].items():
        for rest in _product(cells[1:]):
            yield (item, *rest)


def refuse_hidden_readings(by_words: dict, coordinable) -> None:
    """Raise :class:`GrammarFileError` for the first multiword entry that hides a reading.

    ``by_words`` maps each entry's words to its entries (one per category).
    """
    chart = _Chart(by_words, coordinable)
    for words, entries in sorted(by_words.items(), key=lambda item: len(item[0])):
        if len(words) < 2:
            continue
        own = {_key((entry.category, entry.meaning)) for entry in entries}
        for sign, used in chart.from_parts(words).items():
            if _key(sign) in own:
                continue
            entry = entries[0]
            named = "; ".join(part.describe() for part in used)
            raise GrammarFileError(
                f"the multiword entry {entry.describe()} also reads as {named}: "
                "the lexicon is ambiguous",
                entry.source[0],
                entry.source[1],
                entry.column,
            )
