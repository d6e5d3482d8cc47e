r"""A small CKY chart parser over a grammar's lexicon: the reference the main parser must match.

It shares nothing with the main parser but the lexicon entries and the combinators of
:mod:`adverbs.language.combinators` (their category and meaning functions). It does its own reading
of the text by the rules of the language: lower case, commas as words of their own, trailing
punctuation dropped, the longest entry or filler first ("a little bit" is one degree word, not "a
little" and "bit"; the load-time check of :mod:`adverbs.grammar.overlaps` makes sure no entry on its
own hides another reading), the filler rules (a filler goes, and so does punctuation between it and
the phrase at the start or end, a coordinator right after leading fillers, a comma before a
coordinator or a contrast, a verb after a coordinator), and the rule for words with several
categories (a right-looking category is kept when the next word can begin its argument, and then
alone; otherwise such categories are dropped), with argument-beginnings found by its own closure.
Then every span, every split, every pair of signs.

It is slow and meant for tests::

    >>> from adverbs import load_grammar
    >>> from adverbs.parsing.reference import meanings
    >>> meanings(load_grammar("fetch-slide"), "a little higher and much more to the left")
    {(Fraction(1, 1), Fraction(-3, 1))}
"""

from __future__ import annotations

from fractions import Fraction
from itertools import product

from adverbs.language import semantics
from adverbs.language.categories import (
    CONJ,
    CONTRAST,
    DESCRIBED_SKILL,
    FORWARD,
    ROOT,
    Functor,
    S,
    is_adverb,
)
from adverbs.language.combinators import COMBINATORS
from adverbs.language.combinators import FORWARD as FORWARD_APPLICATION

Sign = tuple  # (category, meaning)
FILLER = "filler"


def canonical_words(text: str, trailing=()) -> tuple[str, ...]:
    """Lower-case words, commas split off, trailing punctuation removed."""
    spaced = text.lower().replace(",", " , ")
    for mark in trailing:
        if mark != ",":
            spaced = spaced.replace(mark, f" {mark} ")
    words = spaced.split()
    while words and words[-1] in trailing:
        words.pop()
    return tuple(words)


class _Reference:
    def __init__(self, grammar):
        entries = list(getattr(grammar.lexicon, "entries", grammar.lexicon))
        grouped: dict[tuple[str, ...], list] = {}
        for entry in entries:
            grouped.setdefault(tuple(w.lower() for w in entry.words), []).append(entry)
        self.items: dict[tuple[str, ...], list | str] = dict(grouped)  # entries, or FILLER
        for filler in getattr(grammar, "fillers", ()):
            self.items.setdefault(tuple(filler.lower().replace(",", " , ").split()), FILLER)
        self.coordinable = tuple(_attribute(grammar, "coordinable"))
        self.start = tuple(_attribute(grammar, "start_categories"))
        self.trailing = tuple(_attribute(grammar, "trailing"))
        self.longest = max((len(words) for words in self.items), default=1)
        self._argument_beginnings(entries)

    def _argument_beginnings(self, entries) -> None:
        lexical = {entry.category for entry in entries}
        found = set(lexical)
        first = {category: {category} for category in lexical}
        while True:
            grown = False
            for combinator in COMBINATORS:
                for children in product(sorted(found, key=str), repeat=combinator.arity):
                    result = combinator.categories(children, self.coordinable)
                    if result is None:
                        continue
                    if result not in found:
                        found.add(result)
                        grown = True
                    before = len(first.setdefault(result, set()))
                    first[result] |= first.get(children[0], set())
                    grown |= len(first[result]) != before
            if not grown:
                break
        self.begins: dict = {}
        for children in product(sorted(found, key=str), repeat=2):
            if (
                children[0] in lexical
                and FORWARD_APPLICATION.categories(children, self.coordinable) is not None
            ):
                self.begins.setdefault(children[0], set()).update(first.get(children[1], ()))

    def segmentation(self, words):
        """Entries and fillers covering the words: the cut that leaves the fewest words over,
        the longest entry first among equal cuts; ``None`` if a word is left over."""
        n = len(words)
        best: dict[int, tuple[int, list]] = {n: (0, [])}
        for start in range(n - 1, -1, -1):
            options = [(best[start + 1][0] + 1, -(start + 1), None)]
            for stop in range(start + 1, min(n, start + self.longest) + 1):
                if words[start:stop] in self.items:
                    options.append((best[stop][0], -stop, words[start:stop]))
            left, stop, key = min(options, key=lambda option: option[:2])
            best[start] = (left, [key] + best[-stop][1])
        left, keys = best[0]
        return None if left else [self.items[key] for key in keys]

    @staticmethod
    def without_fillers(items):
        def role(item):
            if item == FILLER:
                return FILLER
            if (
                len(item[0].words) == 1
                and not item[0].words[0].isalnum()
                and any(e.category == CONJ for e in item)
            ):
                return ","
            if any(e.category == CONTRAST for e in item):
                return CONTRAST
            if any(e.category == S for e in item):
                return S
            return CONJ if any(e.category == CONJ for e in item) else "other"

        roles = [role(item) for item in items]
        start, stop, dropped = 0, len(items), False
        while start < stop and roles[start] == FILLER:
            while start < stop and roles[start] == FILLER:
                start, dropped = start + 1, True
            while start < stop and roles[start] == ",":
                start += 1
        if dropped and start < stop and roles[start] == CONJ:
            start += 1
        while stop > start and roles[stop - 1] == FILLER:
            while stop > start and roles[stop - 1] == FILLER:
                stop -= 1
            while stop > start and roles[stop - 1] == ",":
                stop -= 1
        kept: list[int] = []
        for index in range(start, stop):
            if roles[index] == FILLER:
                continue
            if kept and roles[kept[-1]] == "," and roles[index] in (",", CONJ, CONTRAST):
                kept[-1] = index
                continue
            if kept and roles[index] == S and roles[kept[-1]] in (",", CONJ):
                continue
            kept.append(index)
        return [items[i] for i in kept]

    def tagged(self, items):
        """Each item's signs after the rule for words with several categories."""
        signs: list[set] = [set() for _ in items]
        following: set | None = None
        for index in range(len(items) - 1, -1, -1):
            entries = items[index]
            right = [
                e
                for e in entries
                if isinstance(e.category, Functor)
                and e.category.slash == FORWARD
                and e.category.feature is None
            ]
            fitting = [
                e
                for e in right
                if following is not None
                and any(c in self.begins.get(e.category, ()) for c in following)
            ]
            chosen = (
                fitting if len(fitting) == 1 else [e for e in entries if e not in right] or right
            )
            signs[index] = {(e.category, e.meaning) for e in chosen}
            following = {category for category, _ in signs[index]}
        return signs

    def chart(self, signs) -> set:
        n = len(signs)
        chart = {(i, i + 1): set(signs[i]) for i in range(n)}
        for width in range(2, n + 1):
            for i in range(n - width + 1):
                j = i + width
                cell = chart.setdefault((i, j), set())
                for combinator in COMBINATORS:
                    for bounds in _splits(i, j, combinator.arity):
                        cells = [list(chart[span]) for span in zip(bounds, bounds[1:])]
                        for parts in product(*cells):
                            category = combinator.categories(
                                tuple(p[0] for p in parts), self.coordinable
                            )
                            if category is None:
                                continue
                            try:
                                cell.add(
                                    (
                                        category,
                                        combinator.meaning(tuple(p[1] for p in parts), category),
                                    )
                                )
                            except semantics.MeaningError:
                                continue
        return {sign for sign in chart[(0, n)] if _is_root(sign[0], self.start)}


def _splits(start: int, stop: int, parts: int):
    """Every way to cut ``start..stop`` into ``parts`` non-empty spans, as boundary tuples."""
    if parts == 1:
        yield (start, stop)
        return
    for cut in range(start + 1, stop - parts + 2):
        for rest in _splits(cut, stop, parts - 1):
            yield (start, *rest)


def _attribute(grammar, name: str):
    return getattr(grammar, name, None) or getattr(grammar.lexicon, name, ())


def _is_root(category, start) -> bool:
    plain = category.plain
    if plain not in {c.plain for c in start}:
        return False
    return (
        category == S
        or category == DESCRIBED_SKILL
        or (is_adverb(category) and category.feature in ROOT)
    )


def chart_parse(grammar, text: str) -> list[Sign]:
    """Every sign (category, meaning) that covers the whole text and has a root category."""
    reference = _Reference(grammar)
    words = canonical_words(text, reference.trailing)
    items = reference.segmentation(words)
    items = reference.without_fillers(items) if items else None
    return list(reference.chart(reference.tagged(items))) if items else []


def meanings(grammar, text: str) -> set[tuple[Fraction, ...]]:
    """The distinct raw vectors of the complete, non-zero readings of ``text``."""
    found = set()
    for _category, meaning in chart_parse(grammar, text):
        shift = semantics.root_shift(meaning)
        if shift is not None and not shift.is_zero:
            found.add(shift.raw)
    return found
