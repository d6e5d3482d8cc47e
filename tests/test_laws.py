"""The laws of the adverb language, as hypothesis properties over generated phrases.

Phrases and their expected raw vectors come from :mod:`adverbs.testing`, which builds them from
the lexicon entries alone; the parser has to agree. The reference CKY parser of
:mod:`adverbs.parsing.reference` is a second, independent oracle.
"""

from __future__ import annotations

from dataclasses import replace
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from adverbs import AdverbError, PhraseError, UnknownWordError, load_grammar
from adverbs.parsing.reference import meanings as reference_meanings
from adverbs.testing import Vocabulary, conjuncts, phrases, render, sum_raw, word_soup

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
GRAMMARS = {name: load_grammar(name) for name in ("ball-throw", "fetch-slide", "fetch-place")}
FETCH = GRAMMARS["fetch-slide"]
GRIPPER_FILE = EXAMPLES / "gripper.ccg"
GRIPPER = load_grammar(GRIPPER_FILE)

few = settings(max_examples=40)
some = settings(max_examples=80)

grammar_names = st.sampled_from(sorted(GRAMMARS))


def raw_of(grammar, text: str) -> tuple[Fraction, ...]:
    return grammar.parse(text).raw


@st.composite
def grammar_and_phrase(draw, **options):
    name = draw(grammar_names)
    return GRAMMARS[name], draw(phrases(GRAMMARS[name], **options))


# The generator itself ---------------------------------------------------------------------


@some
@given(grammar_and_phrase())
def test_generated_phrases_parse_to_the_vector_the_lexicon_gives(pair):
    grammar, phrase = pair
    reading = grammar.parse(phrase.text)
    assert reading.raw == phrase.raw
    assert reading.normalized == phrase.normalized


@few
@given(phrases(GRIPPER))
def test_the_strategies_work_for_a_grammar_file_of_ones_own(phrase):
    assert GRIPPER.parse(phrase.text).raw == phrase.raw
    assert reference_meanings(GRIPPER, phrase.text) == {phrase.raw}


def test_the_papers_example():
    reading = FETCH.parse("A little higher and much more to the left")
    assert reading.raw == (1, -3)
    assert reading.normalized == (Fraction(1, 3), -1)
    np.testing.assert_array_equal(reading.vector, [1 / 3, -1.0])


# Magnitudes and degree words --------------------------------------------------------------


def _degree_words(grammar, value):
    vocabulary = Vocabulary.from_grammar(grammar)
    return [text for text, scale in vocabulary.degrees if scale == value]


@pytest.mark.parametrize("name", sorted(GRAMMARS))
def test_the_papers_scale_bare_two_small_one_large_three(name):
    grammar = GRAMMARS[name]
    small, large = _degree_words(grammar, Fraction(1, 2)), _degree_words(grammar, Fraction(3, 2))
    assert {"a little", "a bit", "a little bit", "slightly", "a tad"} <= set(small)
    assert {"much", "a lot", "way", "far"} <= set(large)
    magnitudes = {
        "": 2,
        "more": 2,
        "further": 2,
        "farther": 2,
        "much more": 3,
        "a little more": 1,
        "a lot further": 3,
    }
    magnitudes.update({word: 1 for word in small})
    magnitudes.update({word: 3 for word in large})
    for index, axis in enumerate(grammar.axes):
        for pole, sign in zip(grammar.poles[axis], (1, -1)):
            for degree, magnitude in magnitudes.items():
                expected = [0] * len(grammar.axes)
                expected[index] = sign * magnitude
                text = f"{degree} {pole}".strip()
                assert raw_of(grammar, text) == tuple(expected), text


@some
@given(
    grammar_names.flatmap(
        lambda n: st.tuples(
            st.just(GRAMMARS[n]),
            conjuncts(GRAMMARS[n]),
            st.sampled_from(Vocabulary.from_grammar(GRAMMARS[n]).degrees),
        )
    )
)
def test_a_degree_word_scales_what_follows_it(case):
    grammar, conjunct, (degree, scale) = case
    # "a little" before "bit less fast" reads as the one entry "a little bit": another phrase.
    assume(not Vocabulary.from_grammar(grammar).run_together([degree, *conjunct.pieces]))
    scaled = raw_of(grammar, f"{degree} {conjunct.text}")
    assert scaled == tuple(scale * value for value in raw_of(grammar, conjunct.text))


@few
@given(
    grammar_names.flatmap(
        lambda n: st.tuples(
            st.just(GRAMMARS[n]),
            st.lists(
                st.sampled_from(Vocabulary.from_grammar(GRAMMARS[n]).degrees),
                min_size=2,
                max_size=4,
            ),
            st.sampled_from(Vocabulary.from_grammar(GRAMMARS[n]).adverbs),
        )
    )
)
def test_stacked_degree_words_multiply(case):
    grammar, degrees, (adverb, shift) = case
    factor = Fraction(1)
    for _, scale in degrees:
        factor *= scale
    pieces = [*(word for word, _ in degrees), adverb]
    # Neighbours that spell a longer entry ("a little" + "bit") are that entry, by longest match.
    assume(not Vocabulary.from_grammar(grammar).run_together(pieces))
    assert raw_of(grammar, " ".join(pieces)) == tuple(factor * value for value in shift)


@few
@given(grammar_and_phrase(max_conjuncts=3, verbs=False, endings=False, restating=False), st.data())
def test_a_degree_word_binds_tighter_than_and(pair, data):
    grammar, phrase = pair
    assume(len(phrase.conjuncts) >= 2)
    degree, scale = data.draw(st.sampled_from(Vocabulary.from_grammar(grammar).degrees))
    first = phrase.conjuncts[0]
    scaled_first = replace(
        first, degrees=(degree, *first.degrees), raw=tuple(scale * v for v in first.raw)
    )
    rest = sum_raw(phrase.conjuncts[1:], len(grammar.axes))
    expected = tuple(a + b for a, b in zip(scaled_first.raw, rest))
    assume(any(expected))
    assume(not Vocabulary.from_grammar(grammar).run_together(scaled_first.pieces))
    text = render(None, (scaled_first, *phrase.conjuncts[1:]), phrase.coordinators)
    assert raw_of(grammar, text) == expected


def test_a_degree_word_before_a_coordination_scales_only_its_own_adverb():
    assert raw_of(FETCH, "much higher and to the left") == (3, -2)
    assert raw_of(FETCH, "to the left and a little higher, lower") == (-1, -2)


# Antonyms, coordination, order ------------------------------------------------------------


def _antonyms(grammar, positive: bool = False) -> dict[str, str]:
    """Each adverb (or positive form) -> the first of the lexicon with the opposite displacement."""
    vocabulary = Vocabulary.from_grammar(grammar)
    words = vocabulary.positives if positive else vocabulary.adverbs
    by_shift: dict[tuple, list[str]] = {}
    for text, shift in words:
        by_shift.setdefault(shift, []).append(text)
    return {
        text: by_shift[tuple(-v for v in shift)][0]
        for text, shift in words
        if tuple(-v for v in shift) in by_shift
    }


@pytest.mark.parametrize("name", sorted(GRAMMARS))
def test_every_pole_word_has_its_antonym(name):
    grammar = GRAMMARS[name]
    antonyms = _antonyms(grammar)
    for positive, negative in grammar.poles.values():
        assert raw_of(grammar, positive) == tuple(-v for v in raw_of(grammar, negative))
        assert positive in antonyms and negative in antonyms


@some
@given(grammar_and_phrase())
def test_antonyms_negate(pair):
    grammar, phrase = pair
    antonyms = {False: _antonyms(grammar), True: _antonyms(grammar, positive=True)}
    assume(all(c.adverb in antonyms[c.flip is not None] for c in phrase.conjuncts))
    flipped = tuple(
        replace(c, adverb=antonyms[c.flip is not None][c.adverb], raw=tuple(-v for v in c.raw))
        for c in phrase.conjuncts
    )
    assume(
        not Vocabulary.from_grammar(grammar).run_together(replace(phrase, conjuncts=flipped).pieces)
    )
    text = render(phrase.verb, flipped, phrase.coordinators, phrase.ending)
    assert raw_of(grammar, text) == tuple(-v for v in raw_of(grammar, phrase.text))


@some
@given(
    grammar_names.flatmap(
        lambda n: st.tuples(
            st.just(GRAMMARS[n]),
            phrases(GRAMMARS[n], endings=False, restating=False),
            phrases(GRAMMARS[n], verbs=False, endings=False, restating=False),
            st.sampled_from(_adding(GRAMMARS[n])),
        )
    )
)
def test_coordination_adds(case):
    grammar, left, right, coordinator = case
    total = tuple(a + b for a, b in zip(left.raw, right.raw))
    assume(any(total))
    joined = render(
        left.verb,
        (*left.conjuncts, *right.conjuncts),
        (*left.coordinators, coordinator, *right.coordinators),
    )
    assert raw_of(grammar, joined) == total


def _adding(grammar) -> list[str]:
    """The coordinators that add (all but the comma and its kin, which restate)."""
    vocabulary = Vocabulary.from_grammar(grammar)
    return [c for c in vocabulary.coordinators if c not in vocabulary.restating]


@some
@given(grammar_and_phrase(restating=False), st.randoms(use_true_random=False))
def test_any_order_of_conjuncts_means_the_same(pair, random):
    grammar, phrase = pair
    order = list(range(len(phrase.conjuncts)))
    random.shuffle(order)
    assert raw_of(grammar, phrase.reordered(order).text) == raw_of(grammar, phrase.text)


# Surface form ----------------------------------------------------------------------------


@st.composite
def respelled(draw, text: str, trailing: tuple[str, ...]) -> str:
    """``text`` with random case, runs of spaces and tabs, spaced commas, trailing punctuation."""
    cased = "".join(ch.upper() if draw(st.booleans()) else ch.lower() for ch in text)
    cased = "".join(draw(st.sampled_from([",", " ,"])) if ch == "," else ch for ch in cased)
    gaps = st.sampled_from([" ", "  ", "   ", "\t", " \t "])
    words = cased.split(" ")
    spaced = words[0] + "".join(draw(gaps) + word for word in words[1:])
    before = draw(st.sampled_from(["", " ", "  "]))
    after = draw(st.lists(st.sampled_from(list(trailing)), max_size=2)) if trailing else []
    return (
        before
        + spaced
        + draw(st.sampled_from(["", " "]))
        + "".join(after)
        + draw(st.sampled_from(["", " ", "\n"]))
    )


@some
@given(grammar_and_phrase(endings=False), st.data())
def test_case_spacing_and_trailing_punctuation_do_not_matter(pair, data):
    grammar, phrase = pair
    variant = data.draw(respelled(phrase.text, tuple(grammar.trailing)))
    assert raw_of(grammar, variant) == phrase.raw


# Print, then parse again ------------------------------------------------------------------


@some
@given(
    grammar_names.flatmap(
        lambda n: st.tuples(
            st.just(GRAMMARS[n]),
            st.lists(
                st.integers(-3, 3), min_size=len(GRAMMARS[n].axes), max_size=len(GRAMMARS[n].axes)
            ).filter(any),
        )
    )
)
def test_realise_then_parse_gives_the_vector_back(case):
    grammar, raw = case
    assert raw_of(grammar, grammar.realise(raw)) == tuple(raw)


def _leaf_words(node) -> list[str]:
    if "word" in node:
        return [node["word"]]
    return [word for child in node["children"] for word in _leaf_words(child)]


@some
@given(grammar_and_phrase())
def test_the_printed_derivation_parses_to_the_same_meaning(pair):
    grammar, phrase = pair
    reading = grammar.parse(phrase.text)
    from_json = " ".join(_leaf_words(reading.derivation.to_json()))
    from_text = " ".join(
        line.split('"')[1]
        for line in reading.derivation.to_text().splitlines()
        if line.count('"') >= 2
    )
    assert from_json == from_text
    again = grammar.parse(from_json)
    assert again.raw == reading.raw and again.meaning == reading.meaning


# Extension, normalisation ------------------------------------------------------------------


@pytest.fixture(scope="module")
def extended():
    return {name: load_grammar(name, extra=[GRIPPER_FILE]) for name in GRAMMARS}


def test_the_example_axis_comes_after_the_old_ones(extended):
    for name, grammar in extended.items():
        assert grammar.axes == (*GRAMMARS[name].axes, "force")
        assert grammar.parse("much tighter").raw == (0,) * len(GRAMMARS[name].axes) + (3,)


@some
@given(grammar_and_phrase())
def test_an_extra_axis_file_leaves_old_phrases_unchanged(extended, pair):
    grammar, phrase = pair
    bigger = extended[grammar.name]
    old = grammar.parse(phrase.text)
    new = bigger.parse(phrase.text)
    count = len(grammar.axes)
    assert new.raw[:count] == old.raw and not any(new.raw[count:])
    np.testing.assert_array_equal(new.vector[:count], old.vector)


@some
@given(grammar_and_phrase(max_conjuncts=6, max_degrees=3))
def test_normalised_values_stay_in_the_unit_interval(pair):
    grammar, phrase = pair
    reading = grammar.parse(phrase.text)
    assert all(-1 <= value <= 1 for value in reading.normalized)
    assert reading.normalized == tuple(
        max(Fraction(-1), min(Fraction(1), v / 3)) for v in reading.raw
    )
    np.testing.assert_allclose(
        reading.vector, [float(v) for v in reading.normalized], rtol=0, atol=1e-15
    )
    np.testing.assert_array_equal(grammar.embed(phrase.text), reading.vector)


# The reference parser -------------------------------------------------------------------------


@some
@given(grammar_and_phrase())
def test_the_reference_cky_parser_agrees_on_generated_phrases(pair):
    grammar, phrase = pair
    assert reference_meanings(grammar, phrase.text) == {grammar.parse(phrase.text).raw}


@some
@given(grammar_names.flatmap(lambda n: st.tuples(st.just(GRAMMARS[n]), word_soup(GRAMMARS[n]))))
def test_the_reference_cky_parser_agrees_on_any_sequence_of_lexicon_words(case):
    grammar, text = case
    expected = reference_meanings(grammar, text)
    try:
        readings = grammar.parse_all(text)
    except PhraseError:
        assert expected == set(), f"{text!r} was rejected; the reference reads {expected}"
    else:
        assert {reading.raw for reading in readings} == expected


# Fuzzing ------------------------------------------------------------------------------------


def _words(grammar):
    return sorted({" ".join(entry.words) for entry in grammar.lexicon} | {"it", "the", "to"})


junk = st.one_of(
    st.text(max_size=6),
    st.sampled_from(
        [
            "higer",
            "not",
            "very",
            "!",
            "?",
            ",",
            ".",
            ";",
            "…",
            "'",
            "-",
            "  ",
            "\t",
            "\n",
            "\x00",
            "é",
            "ß",
            "İ",
            "ﬁ",
            "😀",
            "\u200b",
            "\u0301",
            "a_little",
            "alittle",
            "higherand",
            "to the",
            "a",
            "bit",
        ]
    ),
)


@settings(max_examples=300)
@given(
    grammar_names.flatmap(
        lambda n: st.tuples(
            st.just(GRAMMARS[n]),
            st.lists(st.one_of(st.sampled_from(_words(GRAMMARS[n])), junk), max_size=8),
            st.lists(st.sampled_from(["", " ", "  ", "\t"]), min_size=8, max_size=8),
        )
    )
)
def test_arbitrary_text_raises_only_phrase_errors_with_a_column_inside_it(case):
    grammar, pieces, gaps = case
    text = "".join(piece + gap for piece, gap in zip(pieces, gaps))
    for operation in (grammar.parse, grammar.parse_all, grammar.embed):
        try:
            operation(text)
        except PhraseError as error:
            assert isinstance(error, AdverbError)
            assert 1 <= error.column <= max(len(text), 1), (text, error.column, error)
            assert error.message
            if isinstance(error, UnknownWordError):
                assert not text[error.column - 1].isspace()


@settings(max_examples=100)
@given(
    grammar_names,
    st.one_of(
        st.binary(max_size=20), st.integers(), st.none(), st.lists(st.text(max_size=3), max_size=3)
    ),
)
def test_input_that_is_not_text_raises_only_the_toolkits_errors(name, value):
    try:
        GRAMMARS[name].parse(value)
    except AdverbError:
        pass


@pytest.mark.parametrize(
    "text", ["higher and " * 150 + "lower", "higher " * 3000, "x" * 20000, "higher" + " " * 20000]
)
def test_very_long_input_raises_a_phrase_error_with_a_column_inside_it(text):
    try:
        FETCH.parse(text)
    except PhraseError as error:
        assert 1 <= error.column <= len(text)
