"""The phrase builder behind :mod:`adverbs.testing`: a grammar's words sorted by what they do
(:class:`Vocabulary`), and phrases built from them with their expected raw vectors by the laws
of the language, drawing through two functions so that hypothesis and a seeded
:class:`numpy.random.Generator` (:func:`random_phrase`) share it. Nothing here needs
hypothesis."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from fractions import Fraction
from typing import Protocol, TypeVar

from adverbs.language.categories import (
    ADVERB,
    CONJ,
    CONTRAST,
    DESCRIPTION,
    FRAME,
    POSITIVE,
    REPAIR,
    Category,
    S,
)
from adverbs.language.meanings import Previous

PRE = Category.parse(r"(S\S)/(S\S)")
POST = Category.parse(r"(S\S)[m]\(S\S)")
TOO = Category.parse(r"(S\S)[d]/(S\S)[p]")
LESS = Category.parse(r"(S\S)/(S\S)[p]")
VERY = Category.parse(r"((S\S)/(S\S))/((S\S)/(S\S))")


@dataclass(frozen=True)
class Vocabulary:
    """A grammar's lexicon sorted by what a phrase builder does with each entry.

    ``adverbs``, ``positives`` and ``described`` hold ``(text, raw displacement)`` pairs; the
    degree words and flips ``(text, scale)`` pairs.
    """

    axes: tuple[str, ...]
    adverbs: tuple[tuple[str, tuple[Fraction, ...]], ...]
    degrees: tuple[tuple[str, Fraction], ...]
    coordinators: tuple[str, ...]
    verbs: tuple[str, ...]
    trailing: tuple[str, ...]
    post_degrees: tuple[tuple[str, Fraction], ...] = ()
    positives: tuple[tuple[str, tuple[Fraction, ...]], ...] = ()
    described: tuple[tuple[str, tuple[Fraction, ...]], ...] = ()
    too: tuple[tuple[str, Fraction], ...] = ()
    less: tuple[tuple[str, Fraction], ...] = ()
    intensifiers: tuple[tuple[str, Fraction], ...] = ()
    contrasts: tuple[str, ...] = ()
    frames: tuple[str, ...] = ()
    fillers: tuple[str, ...] = ()
    restating: tuple[str, ...] = ()
    """The coordinators after which a conjunct that names an axis again says the last word."""
    repairs: tuple[str, ...] = ()
    contexts: tuple[tuple[str, object], ...] = ()
    """References to the last step: ``(text, Previous meaning)``."""
    entries: frozenset = frozenset()
    """Every entry's and filler's words, to keep neighbours from running into a longer entry."""

    def run_together(self, pieces: Sequence[str]) -> bool:
        """Whether a piece and the start of the next spell a longer entry ("a little" + "bit"),
        which the tokenizer would then read as one word."""
        words = [tuple(piece.lower().replace(",", " , ").split()) for piece in pieces if piece]
        for left, right in zip(words, words[1:]):
            if any(left + right[:k] in self.entries for k in range(1, len(right) + 1)):
                return True
        return False

    @staticmethod
    def from_grammar(grammar) -> Vocabulary:
        found: dict[str, list] = {}
        shifts = {
            ADVERB: "adverbs",
            ADVERB.with_feature(POSITIVE): "positives",
            ADVERB.with_feature(DESCRIPTION): "described",
        }
        scales = {
            PRE: "degrees",
            POST: "post_degrees",
            TOO: "too",
            LESS: "less",
            VERY: "intensifiers",
        }
        words = {
            CONJ: "coordinators",
            CONTRAST: "contrasts",
            FRAME: "frames",
            S: "verbs",
            REPAIR: "repairs",
        }
        for entry in lexicon_entries(grammar):
            text, category = entry_text(entry), entry.category
            if isinstance(entry.meaning, Previous):
                found.setdefault("contexts", []).append((text, entry.meaning))
                continue
            if category == CONJ and getattr(entry.meaning, "restates", False):
                found.setdefault("restating", []).append(text)
            if category in shifts:
                found.setdefault(shifts[category], []).append((text, entry.meaning.raw))
            elif category in scales:
                found.setdefault(scales[category], []).append((text, entry.meaning.value))
            elif category in words:
                found.setdefault(words[category], []).append(text)
        trailing = tuple(
            getattr(grammar, "trailing", ()) or getattr(grammar.lexicon, "trailing", ())
        )
        fillers = tuple(getattr(grammar, "fillers", ()))
        entries = frozenset(tuple(e.words) for e in lexicon_entries(grammar)) | frozenset(
            tuple(f.replace(",", " , ").split()) for f in fillers
        )
        return Vocabulary(
            tuple(grammar.axes),
            trailing=trailing,
            fillers=fillers,
            entries=entries,
            **{name: tuple(values) for name, values in found.items()},
            **{
                name: ()
                for name in ("adverbs", "degrees", "coordinators", "verbs")
                if name not in found
            },
        )


def lexicon_entries(grammar) -> list:
    """The entries of ``grammar.lexicon`` (a lexicon object or a plain sequence of entries)."""
    lexicon = grammar.lexicon
    return list(getattr(lexicon, "entries", lexicon))


def entry_text(entry) -> str:
    """An entry's words as a person writes them ("a little", ",", ", and")."""
    return " ".join(entry.words).replace(" ,", ",")


@dataclass(frozen=True)
class Conjunct:
    """Degree words, an adverb (or a flip and a positive form), degree words after it, and the
    displacement they denote."""

    degrees: tuple[str, ...]
    adverb: str
    raw: tuple[Fraction, ...]
    after: tuple[str, ...] = ()
    flip: str | None = None

    @property
    def pieces(self) -> tuple[str, ...]:
        return (*self.degrees, *([self.flip] if self.flip else []), self.adverb, *self.after)

    @property
    def text(self) -> str:
        return " ".join(self.pieces)


@dataclass(frozen=True)
class GeneratedPhrase:
    """A grammatical phrase, how it was built, and the raw vector the lexicon says it has."""

    verb: str | None
    conjuncts: tuple[Conjunct, ...]
    coordinators: tuple[str, ...]
    ending: str
    raw: tuple[Fraction, ...]
    frame: str | None = None

    @property
    def text(self) -> str:
        text = render(self.verb, self.conjuncts, self.coordinators, self.ending)
        return f"{self.frame} {text}" if self.frame else text

    @property
    def normalized(self) -> tuple[Fraction, ...]:
        return tuple(max(Fraction(-1), min(Fraction(1), value / 3)) for value in self.raw)

    @property
    def pieces(self) -> list[str]:
        """The entries of the phrase in order: verb, frame, degree words, adverbs, coordinators."""
        pieces = [p for p in (self.frame, self.verb) if p]
        for index, conjunct in enumerate(self.conjuncts):
            if index:
                pieces.append(self.coordinators[index - 1])
            pieces.extend(conjunct.pieces)
        return pieces

    def reordered(self, order: Sequence[int]) -> GeneratedPhrase:
        """The same phrase with its conjuncts in another order (coordinators stay in place)."""
        return GeneratedPhrase(
            self.verb,
            tuple(self.conjuncts[i] for i in order),
            self.coordinators,
            self.ending,
            self.raw,
            self.frame,
        )


def render(verb, conjuncts, coordinators, ending="") -> str:
    """Words joined with single spaces; a comma sticks to the word before it."""
    parts = [verb] if verb else []
    for index, conjunct in enumerate(conjuncts):
        if index:
            coordinator = coordinators[index - 1]
            if coordinator.startswith(","):
                parts[-1] += ","
                coordinator = coordinator[1:].strip()
            if coordinator:
                parts.append(coordinator)
        parts.append(conjunct.text)
    return " ".join(parts) + ending


def sum_raw(
    conjuncts: Sequence[Conjunct], axes: int, coordinators=(), restating=()
) -> tuple[Fraction, ...]:
    """The raw vector of coordinated conjuncts: their sum, except that after a restating
    coordinator (a comma) a conjunct that names an axis again in the direction the conjuncts
    before it give it says the last word on that axis ("lower, much lower" is 3 lower)."""
    total = [Fraction(0)] * axes
    for number, conjunct in enumerate(conjuncts):
        joined = coordinators[number - 1] if number and number - 1 < len(coordinators) else None
        again = joined in restating
        for index, value in enumerate(conjunct.raw):
            if again and value and total[index] and (value > 0) == (total[index] > 0):
                total[index] = value
            else:
                total[index] += value
    return tuple(total)


Option = TypeVar("Option")


class Choose(Protocol):
    """Picks one of ``options`` (a hypothesis draw, or a seeded generator's choice)."""

    def __call__(self, options: Sequence[Option], /) -> Option: ...


Integer = Callable[[int, int], int]


def _conjunct(
    vocabulary: Vocabulary,
    choose: Choose,
    integer: Integer,
    max_degrees: int,
    *,
    after: bool,
    flips: bool,
    describe: bool = False,
) -> Conjunct:
    degrees = (
        [choose(vocabulary.degrees) for _ in range(integer(0, max_degrees))]
        if vocabulary.degrees
        else []
    )
    factor = Fraction(1)
    for _, scale in degrees:
        factor *= scale
    flip = None
    if describe:
        if vocabulary.too and vocabulary.positives and (not vocabulary.described or integer(0, 1)):
            flip = choose(vocabulary.too)
            adverb, shift = choose(vocabulary.positives)
            factor *= flip[1]
        else:
            adverb, shift = choose(vocabulary.described)
    elif flips and vocabulary.less and vocabulary.positives and integer(0, 3) == 0:
        flip = choose(vocabulary.less)
        adverb, shift = choose(vocabulary.positives)
        factor *= flip[1]
    else:
        adverb, shift = choose(vocabulary.adverbs)
    posts: list[tuple[str, Fraction]] = []
    if after and not describe and vocabulary.post_degrees and integer(0, 3) == 0:
        posts = [choose(vocabulary.post_degrees)]
        factor *= posts[0][1]
    return Conjunct(
        tuple(text for text, _ in degrees),
        adverb,
        tuple(value * factor for value in shift),
        tuple(text for text, _ in posts),
        flip[0] if flip else None,
    )


def build_phrase(
    vocabulary: Vocabulary,
    choose: Choose,
    integer: Integer,
    *,
    max_conjuncts: int = 4,
    max_degrees: int = 2,
    verbs: bool = True,
    endings: bool = True,
    after: bool = True,
    flips: bool = True,
    restating: bool = True,
) -> GeneratedPhrase:
    """One command phrase from choices made by ``choose(options)`` and ``integer(low, high)``;
    ``restating`` False leaves out the coordinators that restate (the comma), so that the
    phrase's vector is the sum of its conjuncts'."""
    conjuncts = [
        _conjunct(vocabulary, choose, integer, max_degrees, after=after, flips=flips)
        for _ in range(integer(1, max_conjuncts))
    ]
    joiners = vocabulary.coordinators
    if not restating:
        joiners = tuple(c for c in joiners if c not in vocabulary.restating) or joiners
    coordinators = tuple(choose(joiners) for _ in conjuncts[1:])
    verb: str | None = None
    if verbs and vocabulary.verbs and integer(0, 1):
        verb = choose(vocabulary.verbs)
    ending = ""
    if endings and vocabulary.trailing and integer(0, 2) == 0:
        ending = choose(vocabulary.trailing)
    raw = sum_raw(conjuncts, len(vocabulary.axes), coordinators, vocabulary.restating)
    return GeneratedPhrase(verb, tuple(conjuncts), coordinators, ending, raw)


def build_description(
    vocabulary: Vocabulary,
    choose: Choose,
    integer: Integer,
    *,
    max_conjuncts: int = 3,
    max_degrees: int = 1,
) -> GeneratedPhrase:
    """What went wrong ("it was a bit too fast and too high") and the fix it denotes."""
    conjuncts = [
        _conjunct(vocabulary, choose, integer, max_degrees, after=False, flips=False, describe=True)
        for _ in range(integer(1, max_conjuncts))
    ]
    coordinators = tuple(choose(vocabulary.coordinators) for _ in conjuncts[1:])
    frame = choose(vocabulary.frames) if vocabulary.frames and integer(0, 1) else None
    raw = sum_raw(conjuncts, len(vocabulary.axes), coordinators, vocabulary.restating)
    return GeneratedPhrase(None, tuple(conjuncts), coordinators, "", raw, frame)


def random_phrase(vocabulary: Vocabulary, rng, **options) -> GeneratedPhrase:
    """One phrase drawn with a :class:`numpy.random.Generator` (the builder of
    :func:`adverbs.testing.phrases`)."""
    return build_phrase(
        vocabulary,
        lambda seq: seq[int(rng.integers(len(seq)))],
        lambda low, high: int(rng.integers(low, high + 1)),
        **options,
    )


def distinct_phrases(grammar, count: int, rng, **options) -> list[GeneratedPhrase]:
    """``count`` phrases with distinct texts and non-zero meaning, drawn with ``rng``."""
    vocabulary = Vocabulary.from_grammar(grammar)
    seen: dict[str, GeneratedPhrase] = {}
    attempts = 0
    while len(seen) < count:
        attempts += 1
        if attempts > 100 * count:
            raise ValueError(
                f"the grammar {grammar.name!r} has fewer than {count} distinct "
                f"phrases of this shape"
            )
        phrase = random_phrase(vocabulary, rng, **options)
        if any(phrase.raw) and not vocabulary.run_together(phrase.pieces):
            seen.setdefault(phrase.text, phrase)
    return list(seen.values())
