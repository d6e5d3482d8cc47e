r"""Hypothesis strategies that generate grammatical phrases together with their expected vectors.

The phrases are built from a grammar's lexicon entries, and their raw vectors from the entries'
meanings by the laws of the language (a degree word multiplies the displacement of the adverb
after it, coordination adds), never by calling the parser, so a property test over them checks
the parser against the lexicon. Words are joined with spaces; hypothesis' ``from_lark`` would
glue them under ``%ignore WS``.

Use them to property-test a grammar of your own::

    from hypothesis import given
    from adverbs import load_grammar
    from adverbs.testing import phrases

    GRIPPER = load_grammar("examples/gripper.ccg")

    @given(phrases(GRIPPER))
    def test_my_axis(phrase):
        assert GRIPPER.parse(phrase.text).raw == phrase.raw

The same builder draws from a :class:`numpy.random.Generator` (:func:`random_phrase`), for
benchmarks and data sets that need a fixed, seeded set of phrases; that part works without
hypothesis installed (it comes with the ``test`` extra).
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from typing import Callable, Sequence

from adverbs.semantics import Scale, Shift

try:
    from hypothesis import strategies as st
except ImportError:  # the phrase builder below works without it; the strategies do not
    st = None


@dataclass(frozen=True)
class Vocabulary:
    """A grammar's lexicon sorted by what a phrase builder does with each entry.

    ``adverbs`` and ``degrees`` hold ``(text, value)`` pairs: an adverb's raw displacement over
    the axes, a degree word's scale factor.
    """

    axes: tuple[str, ...]
    adverbs: tuple[tuple[str, tuple[Fraction, ...]], ...]
    degrees: tuple[tuple[str, Fraction], ...]
    coordinators: tuple[str, ...]
    verbs: tuple[str, ...]
    trailing: tuple[str, ...]

    @staticmethod
    def from_grammar(grammar) -> "Vocabulary":
        adverbs, degrees, coordinators, verbs = [], [], [], []
        for entry in lexicon_entries(grammar):
            text = entry_text(entry)
            if isinstance(entry.meaning, Shift):
                adverbs.append((text, entry.meaning.raw))
            elif isinstance(entry.meaning, Scale):
                degrees.append((text, entry.meaning.value))
            elif str(entry.category) == "conj":
                coordinators.append(text)
            elif str(entry.category) == "S":
                verbs.append(text)
        trailing = tuple(getattr(grammar, "trailing", ()) or getattr(grammar.lexicon, "trailing", ()))
        return Vocabulary(tuple(grammar.axes), tuple(adverbs), tuple(degrees),
                          tuple(coordinators), tuple(verbs), trailing)


def lexicon_entries(grammar) -> list:
    """The entries of ``grammar.lexicon`` (a lexicon object or a plain sequence of entries)."""
    lexicon = grammar.lexicon
    return list(getattr(lexicon, "entries", lexicon))


def entry_text(entry) -> str:
    """An entry's words as a person writes them ("a little", ",", ", and")."""
    return " ".join(entry.words).replace(" ,", ",")


@dataclass(frozen=True)
class Conjunct:
    """Degree words followed by one adverb, with the displacement they denote."""

    degrees: tuple[str, ...]
    adverb: str
    raw: tuple[Fraction, ...]

    @property
    def text(self) -> str:
        return " ".join((*self.degrees, self.adverb))


@dataclass(frozen=True)
class GeneratedPhrase:
    """A grammatical phrase, how it was built, and the raw vector the lexicon says it has."""

    verb: str | None
    conjuncts: tuple[Conjunct, ...]
    coordinators: tuple[str, ...]
    ending: str
    raw: tuple[Fraction, ...]

    @property
    def text(self) -> str:
        return render(self.verb, self.conjuncts, self.coordinators, self.ending)

    @property
    def normalized(self) -> tuple[Fraction, ...]:
        return tuple(max(Fraction(-1), min(Fraction(1), value / 3)) for value in self.raw)

    def reordered(self, order: Sequence[int]) -> "GeneratedPhrase":
        """The same phrase with its conjuncts in another order (coordinators stay in place)."""
        return GeneratedPhrase(self.verb, tuple(self.conjuncts[i] for i in order),
                               self.coordinators, self.ending, self.raw)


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


def build_phrase(vocabulary: Vocabulary, choose: Choose, integer: Integer, *,
                 max_conjuncts: int = 4, max_degrees: int = 2, verbs: bool = True,
                 endings: bool = True) -> GeneratedPhrase:
    """One phrase from choices made by ``choose(options)`` and ``integer(low, high)``."""
    conjuncts = []
    for _ in range(integer(1, max_conjuncts)):
        degrees = [choose(vocabulary.degrees) for _ in range(integer(0, max_degrees))] \
            if vocabulary.degrees else []
        adverb, shift = choose(vocabulary.adverbs)
        factor = Fraction(1)
        for _, scale in degrees:
            factor *= scale
        conjuncts.append(Conjunct(tuple(text for text, _ in degrees), adverb,
                                  tuple(value * factor for value in shift)))
    coordinators = tuple(choose(vocabulary.coordinators) for _ in conjuncts[1:])
    verb = None
    if verbs and vocabulary.verbs and integer(0, 1):
        verb = choose(vocabulary.verbs)
    ending = ""
    if endings and vocabulary.trailing and integer(0, 2) == 0:
        ending = choose(vocabulary.trailing)
    return GeneratedPhrase(verb, tuple(conjuncts), coordinators, ending,
                           sum_raw(conjuncts, len(vocabulary.axes)))


def phrases(grammar, *, max_conjuncts: int = 4, max_degrees: int = 2, verbs: bool = True,
            endings: bool = True, allow_cancelled: bool = False):
    """Grammatical phrases of ``grammar`` as :class:`GeneratedPhrase` values.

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
    """
    _require_hypothesis()
    vocabulary = Vocabulary.from_grammar(grammar)

    @st.composite
    def draw_phrase(draw):
        return build_phrase(
            vocabulary,
            lambda options: draw(st.sampled_from(options)),
            lambda low, high: draw(st.integers(low, high)),
            max_conjuncts=max_conjuncts, max_degrees=max_degrees, verbs=verbs, endings=endings,
        )

    strategy = draw_phrase()
    return strategy if allow_cancelled else strategy.filter(lambda p: any(p.raw))


def conjuncts(grammar, *, max_degrees: int = 2):
    """Single conjuncts (degree words and an adverb) with their displacement."""
    return phrases(grammar, max_conjuncts=1, max_degrees=max_degrees, verbs=False,
                   endings=False).map(lambda phrase: phrase.conjuncts[0])


def word_soup(grammar, *, max_words: int = 8):
    """Arbitrary sequences of lexicon words (grammatical or not), joined with spaces."""
    _require_hypothesis()
    words = sorted({entry_text(entry) for entry in lexicon_entries(grammar)})
    return st.lists(st.sampled_from(words), min_size=1, max_size=max_words).map(" ".join)


def _require_hypothesis() -> None:
    if st is None:
        raise ImportError("the strategies of adverbs.testing need hypothesis "
                          "(pip install 'adverbs[test]')")


def random_phrase(vocabulary: Vocabulary, rng, **options) -> GeneratedPhrase:
    """One phrase drawn with a :class:`numpy.random.Generator` (same builder as :func:`phrases`)."""
    return build_phrase(vocabulary, lambda seq: seq[int(rng.integers(len(seq)))],
                        lambda low, high: int(rng.integers(low, high + 1)), **options)


def distinct_phrases(grammar, count: int, rng, **options) -> list[GeneratedPhrase]:
    """``count`` phrases with distinct texts and non-zero meaning, drawn with ``rng``."""
    vocabulary = Vocabulary.from_grammar(grammar)
    seen: dict[str, GeneratedPhrase] = {}
    attempts = 0
    while len(seen) < count:
        attempts += 1
        if attempts > 100 * count:
            raise ValueError(f"the grammar {grammar.name!r} has fewer than {count} distinct "
                             f"phrases of this shape")
        phrase = random_phrase(vocabulary, rng, **options)
        if any(phrase.raw):
            seen.setdefault(phrase.text, phrase)
    return list(seen.values())
