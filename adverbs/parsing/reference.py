r"""A small CKY chart parser over a grammar's lexicon: the reference the main parser must match.

It shares nothing with the main parser but the lexicon (entries, fillers, refused words, units)
and the combinators of :mod:`adverbs.language.combinators` (their category and meaning
functions). It does its own reading of the text by the rules of the language
(:mod:`adverbs.parsing.reference_text`), and the rule for words with several categories (a
right-looking category is kept when the next word can begin its argument, and then alone;
otherwise such categories are dropped), with argument-beginnings found by its own closure. Then
every span, every split, every tuple of signs; references to the last step resolved against
the context at the leaves.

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
from adverbs.language.categories import DESCRIBED_SKILL, FORWARD, ROOT, Functor, S, is_adverb
from adverbs.language.combinators import COMBINATORS
from adverbs.language.combinators import FORWARD as FORWARD_APPLICATION
from adverbs.language.meanings import Previous, resolve
from adverbs.parsing.reference_text import (
    FILLER,
    TRAILING,
    canonical_words,
    segmentation,
    spaced_words,
    with_elided_step,
    without_fillers,
)

__all__ = ["canonical_words", "chart_parse", "meanings", "readings"]

Sign = tuple  # (category, meaning)


class _Reference:
    def __init__(self, grammar):
        entries = list(getattr(grammar.lexicon, "entries", grammar.lexicon))
        self.grammar = grammar
        self.trailing = tuple(_attribute(grammar, "trailing"))
        found: dict[tuple[str, ...], list] = {}
        for entry in entries:
            found.setdefault(spaced_words(" ".join(entry.words), self.trailing), []).append(entry)
        self.items: dict[tuple[str, ...], object] = {w: tuple(e) for w, e in found.items()}
        for filler in getattr(grammar, "fillers", ()):
            self.items.setdefault(spaced_words(filler, self.trailing), FILLER)
        for mark in self.trailing:
            self.items.setdefault((mark,), TRAILING)
        refused = getattr(getattr(grammar, "_lexicon", None), "refused", ())
        self.refused = frozenset(spaced_words(" ".join(w), self.trailing) for w in refused)
        self.coordinable = tuple(_attribute(grammar, "coordinable"))
        self.start = tuple(_attribute(grammar, "start_categories"))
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
            if FORWARD_APPLICATION.categories(children, self.coordinable) is not None:
                self.begins.setdefault(children[0], set()).update(first.get(children[1], ()))

    def tagged(self, items, context):
        """Each item's signs after the rule for words with several categories, references to
        the last step resolved (``None`` for one that has none to refer to)."""
        signs: list[set | None] = [None] * len(items)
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
            cell = set()
            for e in chosen:
                meaning = e.meaning
                if isinstance(meaning, Previous):
                    meaning = resolve(meaning, context)
                    if meaning is None:
                        return None
                cell.add((e.category, meaning))
            signs[index] = cell
            following = {category for category, _ in cell}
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
                                meaning = combinator.meaning(tuple(p[1] for p in parts), category)
                            except semantics.MeaningError:
                                continue
                            cell.add((category, meaning))
        return {sign for sign in chart[(0, n)] if _is_root(sign[0], self.start)}

    def parse(self, text: str, context) -> list[Sign]:
        words = canonical_words(text, self.trailing)
        items = segmentation(words, self.items, self.longest, self.grammar)
        if not items:
            return []
        items, roles = without_fillers(items, self.refused)
        if not items or TRAILING in items:
            return []
        signs = self.tagged(items, context)
        found = self.chart(signs) if signs is not None else set()
        if found or signs is None:
            return list(found)
        elided = with_elided_step(items, roles)
        if elided is None or context is None:
            # Without a last step, a phrase that needs one has no reading.
            return []
        signs = self.tagged(elided, context)
        return list(self.chart(signs)) if signs is not None else []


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


def _context(grammar, previous):
    if previous is None:
        return None
    if isinstance(previous, str):
        found = readings(grammar, previous)
        if len(found) != 1:
            return None
        raw, amounts = next(iter(found))
        return semantics.Shift.from_fractions(raw, amounts)
    return previous.shift


def chart_parse(grammar, text: str, previous=None) -> list[Sign]:
    """Every sign (category, meaning) that covers the whole text and has a root category;
    ``previous`` is the correction said before (a reading or a phrase)."""
    return _Reference(grammar).parse(text, _context(grammar, previous))


def readings(grammar, text: str, previous=None) -> set[tuple]:
    """The distinct ``(raw vector, amounts)`` of the complete, non-zero readings of ``text``."""
    found = set()
    for _category, meaning in chart_parse(grammar, text, previous):
        shift = semantics.root_shift(meaning)
        if shift is not None and not shift.is_zero:
            amounts = shift.amounts or (None,) * len(shift.numerators)
            found.add((shift.raw, tuple(amounts)))
    return found


def meanings(grammar, text: str, previous=None) -> set[tuple[Fraction, ...]]:
    """The distinct raw vectors of the complete, non-zero readings of ``text``."""
    return {raw for raw, _ in readings(grammar, text, previous)}
