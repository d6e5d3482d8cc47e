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

try:
    from hypothesis import strategies as st

    HAVE_HYPOTHESIS = True
except ImportError:  # the phrase builder below works without it; the strategies do not
    HAVE_HYPOTHESIS = False

from adverbs.language.categories import MODIFIED
from adverbs.testing.builders import (
    Conjunct,
    GeneratedPhrase,
    Vocabulary,
    build_description,
    build_phrase,
    distinct_phrases,
    entry_text,
    lexicon_entries,
    random_phrase,
    render,
    sum_raw,
)


def _require_hypothesis() -> None:
    if not HAVE_HYPOTHESIS:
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
    restating: bool = True,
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
    restating : bool
        Whether conjuncts may be joined by a coordinator that restates (a comma: "lower, much
        lower" is 3 lower); without, a phrase's vector is the sum of its conjuncts'.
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
            restating=restating,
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
