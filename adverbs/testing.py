r"""Hypothesis strategies that generate grammatical phrases together with their expected vectors.

The phrases are built from a grammar's lexicon entries, and their raw vectors from the entries'
meanings by the laws of the language (a degree word multiplies the displacement of the adverb it
goes with, before or after it; "less" and "not as" flip a positive form; coordination adds),
never by calling the parser, so a property test over them checks the parser against the
lexicon. Words are joined with spaces; hypothesis' ``from_lark`` would glue them under
``%ignore WS``.

Use them to property-test a grammar of your own::

    from hypothesis import given
    from adverbs import load_grammar
    from adverbs.testing import phrases

    GRIPPER = load_grammar("examples/gripper.ccg")

    @given(phrases(GRIPPER))
    def test_my_axis(phrase):
        assert GRIPPER.parse(phrase.text).raw == phrase.raw

:func:`descriptions` generates what a person says about the execution just seen ("it was a bit
too fast and too high"), with the fix it denotes. The same builder draws from a
:class:`numpy.random.Generator` (:func:`random_phrase`), for benchmarks and data sets that need a
fixed, seeded set of phrases; that part works without hypothesis installed (it comes with the
``test`` extra).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from fractions import Fraction

from adverbs.language.categories import (
    ADVERB,
    CONJ,
    CONTRAST,
    DESCRIPTION,
    FRAME,
    MODIFIED,
    POSITIVE,
    Category,
    S,
)

try:
    from hypothesis import strategies as st
except ImportError:  # the phrase builder below works without it; the strategies do not
    st = None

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
        words = {CONJ: "coordinators", CONTRAST: "contrasts", FRAME: "frames", S: "verbs"}
        for entry in lexicon_entries(grammar):
            text, category = entry_text(entry), entry.category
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


def sum_raw(conjuncts: Sequence[Conjunct], axes: int) -> tuple[Fraction, ...]:
    total = [Fraction(0)] * axes
    for conjunct in conjuncts:
        for index, value in enumerate(conjunct.raw):
            total[index] += value
    return tuple(total)


Choose = Callable[[Sequence], object]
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
    posts = []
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
) -> GeneratedPhrase:
    """One command phrase from choices made by ``choose(options)`` and ``integer(low, high)``."""
    conjuncts = [
        _conjunct(vocabulary, choose, integer, max_degrees, after=after, flips=flips)
        for _ in range(integer(1, max_conjuncts))
    ]
    coordinators = tuple(choose(vocabulary.coordinators) for _ in conjuncts[1:])
    verb = None
    if verbs and vocabulary.verbs and integer(0, 1):
        verb = choose(vocabulary.verbs)
    ending = ""
    if endings and vocabulary.trailing and integer(0, 2) == 0:
        ending = choose(vocabulary.trailing)
    return GeneratedPhrase(
        verb, tuple(conjuncts), coordinators, ending, sum_raw(conjuncts, len(vocabulary.axes))
    )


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
    return GeneratedPhrase(
        None, tuple(conjuncts), coordinators, "", sum_raw(conjuncts, len(vocabulary.axes)), frame
    )


def _require_hypothesis() -> None:
    if st is None:
        raise ImportError(
            "the strategies of adverbs.testing need hypothesis (pip install 'adverbs[test]')"
        )


def _drawn(draw):
    return (
        lambda options: draw(st.sampled_from(options)),
        lambda low, high: draw(st.integers(low, high)),
    )


def phrases(
    grammar,
    *,
    max_conjuncts: int = 4,
    max_degrees: int = 2,
    verbs: bool = True,
    endings: bool = True,
    allow_cancelled: bool = False,
    after: bool = True,
    flips: bool = True,
):
    """Grammatical command phrases of ``grammar`` as :class:`GeneratedPhrase` values.

    Parameters
    ----------
    grammar : Grammar
        A loaded grammar (``adverbs.load_grammar``).
    max_conjuncts : int
        At most this many coordinated adverbs.
    max_degrees : int
        At most this many stacked degree words in front of each adverb.
    verbs : bool
        Whether a skill verb may open the phrase.
    endings : bool
        Whether trailing punctuation may end the phrase.
    allow_cancelled : bool
        Whether phrases whose displacement is zero ("higher and lower", which the grammar
        rejects) may be generated.
    after : bool
        Whether a degree word may follow an adverb ("higher a bit").
    flips : bool
        Whether a conjunct may be "less" (or "not as") and a positive form.
    """
    _require_hypothesis()
    vocabulary = Vocabulary.from_grammar(grammar)

    @st.composite
    def draw_phrase(draw):
        return build_phrase(
            vocabulary,
            *_drawn(draw),
            max_conjuncts=max_conjuncts,
            max_degrees=max_degrees,
            verbs=verbs,
            endings=endings,
            after=after,
            flips=flips,
        )

    strategy = draw_phrase().filter(lambda p: not vocabulary.run_together(p.pieces))
    return strategy if allow_cancelled else strategy.filter(lambda p: any(p.raw))


def descriptions(grammar, *, max_conjuncts: int = 3):
    """Descriptions of what went wrong, with or without a frame, and the fix they denote."""
    _require_hypothesis()
    vocabulary = Vocabulary.from_grammar(grammar)

    @st.composite
    def draw_description(draw):
        return build_description(vocabulary, *_drawn(draw), max_conjuncts=max_conjuncts)

    return draw_description().filter(lambda p: any(p.raw) and not vocabulary.run_together(p.pieces))


def conjuncts(grammar, *, max_degrees: int = 2, after: bool = True, flips: bool = True):
    """Single command conjuncts (degree words, an adverb, maybe a degree word after it)."""
    return phrases(
        grammar,
        max_conjuncts=1,
        max_degrees=max_degrees,
        verbs=False,
        endings=False,
        after=after,
        flips=flips,
    ).map(lambda phrase: phrase.conjuncts[0])


def word_soup(grammar, *, max_words: int = 8):
    """Arbitrary sequences of lexicon words (grammatical or not), joined with spaces."""
    _require_hypothesis()
    words = sorted({entry_text(entry) for entry in lexicon_entries(grammar)})
    return st.lists(st.sampled_from(words), min_size=1, max_size=max_words).map(" ".join)


def random_phrase(vocabulary: Vocabulary, rng, **options) -> GeneratedPhrase:
    """One phrase drawn with a :class:`numpy.random.Generator` (same builder as :func:`phrases`)."""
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


__all__ = [
    "Vocabulary",
    "Conjunct",
    "GeneratedPhrase",
    "phrases",
    "descriptions",
    "conjuncts",
    "word_soup",
    "random_phrase",
    "distinct_phrases",
    "build_phrase",
    "build_description",
    "render",
    "sum_raw",
    "lexicon_entries",
    "entry_text",
    "MODIFIED",
]
