"""Laws of a conversation, as hypothesis properties: repairs, negated contrast, references to
the last step, quantities with units.

Expected vectors and amounts come from the lexicon entries and the units the grammar declares
(:mod:`adverbs.testing.conversation`), never from the parser; the reference CKY parser is a
second oracle on every kind of phrase.
"""

from __future__ import annotations

from fractions import Fraction

from hypothesis import assume, given, settings
from hypothesis import strategies as st

import adverbs
from adverbs import load_grammar
from adverbs.language.meanings import Previous
from adverbs.parsing.reference import readings as reference_readings
from adverbs.testing import Vocabulary, conjuncts, phrases
from adverbs.testing.conversation import quantities, references, repairs

GRAMMARS = {name: load_grammar(name) for name in ("ball-throw", "fetch-slide")}
VOCABULARIES = {name: Vocabulary.from_grammar(grammar) for name, grammar in GRAMMARS.items()}
names = st.sampled_from(sorted(GRAMMARS))
some = settings(max_examples=60, deadline=None)


def raw(grammar, text: str, previous=None) -> tuple[Fraction, ...]:
    return grammar.parse(text, previous=previous).raw


def _markers(name: str) -> list[str]:
    return list(VOCABULARIES[name].repairs)


# Repairs -------------------------------------------------------------------------------------


@some
@given(names.flatmap(lambda n: st.tuples(st.just(n), repairs(GRAMMARS[n]))))
def test_a_repair_replaces_the_axes_it_names_and_keeps_the_others(case):
    name, (text, expected) = case
    grammar = GRAMMARS[name]
    reading = grammar.parse(text)
    assert reading.raw == expected
    assert "<R>" in reading.derivation.rules
    assert reference_readings(grammar, text) == {(expected, reading.amounts)}


@some
@given(
    names.flatmap(
        lambda n: st.tuples(
            st.just(n),
            repairs(GRAMMARS[n]),
            st.sampled_from(_markers(n)),
            conjuncts(GRAMMARS[n], flips=False),
        )
    )
)
def test_a_repair_of_an_axis_is_idempotent(case):
    name, (text, _), marker, conjunct = case
    grammar, vocabulary = GRAMMARS[name], VOCABULARIES[name]
    once = f"{text}, {marker}, {conjunct.text}"
    twice = f"{once}, {marker}, {conjunct.text}"
    assume(not vocabulary.run_together([marker, ",", *conjunct.pieces]))
    try:
        expected = raw(grammar, once)
    except adverbs.CancelledPhraseError:
        assume(False)
    assert raw(grammar, twice) == expected


@some
@given(
    names.flatmap(
        lambda n: st.tuples(
            st.just(n), conjuncts(GRAMMARS[n], flips=False), st.sampled_from(_markers(n))
        )
    )
)
def test_repairing_with_the_same_phrase_changes_nothing(case):
    name, conjunct, marker = case
    grammar, vocabulary = GRAMMARS[name], VOCABULARIES[name]
    assume(not vocabulary.run_together([*conjunct.pieces, ",", marker, ",", *conjunct.pieces]))
    assert raw(grammar, f"{conjunct.text}, {marker}, {conjunct.text}") == conjunct.raw
    assert raw(grammar, f"{conjunct.text}, {marker}, {marker}, {conjunct.text}") == conjunct.raw


@some
@given(
    names.flatmap(
        lambda n: st.tuples(
            st.just(n),
            conjuncts(GRAMMARS[n], flips=False, after=False),
            st.sampled_from(_markers(n)),
            st.sampled_from(VOCABULARIES[n].post_degrees),
        )
    )
)
def test_a_degree_word_after_a_repair_gives_what_came_before_its_degree(case):
    name, conjunct, marker, (degree, scale) = case
    grammar, vocabulary = GRAMMARS[name], VOCABULARIES[name]
    assume(not vocabulary.run_together([*conjunct.pieces, ",", marker, ",", degree]))
    expected = tuple(2 * scale * (1 if v > 0 else -1) if v else 0 for v in conjunct.raw)
    assert raw(grammar, f"{conjunct.text}, {marker}, {degree}") == expected


@some
@given(
    names.flatmap(lambda n: st.tuples(st.just(n), conjuncts(GRAMMARS[n]), conjuncts(GRAMMARS[n])))
)
def test_after_a_comma_a_conjunct_that_names_an_axis_again_says_the_last_word(case):
    name, first, second = case
    grammar, vocabulary = GRAMMARS[name], VOCABULARIES[name]
    assume(not vocabulary.run_together([*first.pieces, ",", *second.pieces]))
    expected = tuple(
        b if a and b and (a > 0) == (b > 0) else a + b for a, b in zip(first.raw, second.raw)
    )
    assume(any(expected))
    assert raw(grammar, f"{first.text}, {second.text}") == expected


# Negated contrast ---------------------------------------------------------------------------


def _opposites(vocabulary: Vocabulary) -> list[tuple[str, str]]:
    by_shift: dict = {}
    for text, shift in vocabulary.adverbs:
        by_shift.setdefault(shift, text)
    return [
        (text, by_shift[tuple(-v for v in shift)])
        for text, shift in vocabulary.adverbs
        if tuple(-v for v in shift) in by_shift
    ]


@some
@given(
    names.flatmap(
        lambda n: st.tuples(
            st.just(n),
            st.sampled_from(_opposites(VOCABULARIES[n])),
            st.sampled_from([" but", ",", ", but", " but rather"]),
            st.sampled_from([("", Fraction(1))] + list(VOCABULARIES[n].degrees)),
        )
    )
)
def test_not_x_but_its_opposite_is_the_opposite(case):
    name, (word, opposite), joiner, (degree, _) = case
    grammar, vocabulary = GRAMMARS[name], VOCABULARIES[name]
    asserted = f"{degree} {opposite}".strip()
    assume(not vocabulary.run_together(["not", word, *joiner.split(), *asserted.split()]))
    text = f"not {word}{joiner} {asserted}"
    assert raw(grammar, text) == raw(grammar, asserted)
    assert reference_readings(grammar, text) == {(raw(grammar, asserted), (None, None))}


# References to the last step ----------------------------------------------------------------


@some
@given(names.flatmap(lambda n: st.tuples(st.just(n), references(GRAMMARS[n]))))
def test_a_reference_to_the_last_step_is_the_multiple_its_law_gives(case):
    name, (previous, text, expected) = case
    grammar = GRAMMARS[name]
    reading = grammar.parse(text, previous=previous)
    assert reading.raw == expected and reading.used_context
    assert reference_readings(grammar, text, previous) == {(expected, reading.amounts)}
    try:
        grammar.parse(text)
    except adverbs.MissingContextError as error:
        assert 1 <= error.column <= len(text)
    else:
        # Only an entry with a meaning of its own without a last step parses alone.
        assert any(
            isinstance(e.meaning, Previous) and e.meaning.fallback is not None
            for e in grammar.lexicon
            if " ".join(e.words) == text
        )


@some
@given(
    names.flatmap(
        lambda n: st.tuples(
            st.just(n), phrases(GRAMMARS[n], max_conjuncts=2), phrases(GRAMMARS[n], max_conjuncts=2)
        )
    )
)
def test_a_phrase_that_refers_to_no_last_step_means_the_same_after_one(case):
    name, previous, phrase = case
    grammar = GRAMMARS[name]
    reading = grammar.parse(phrase.text, previous=previous.text)
    assert reading.raw == phrase.raw and not reading.used_context


# Quantities ----------------------------------------------------------------------------------


@some
@given(names.flatmap(lambda n: st.tuples(st.just(n), quantities(GRAMMARS[n]))))
def test_a_quantity_gives_its_amount_in_the_axis_unit_and_keeps_the_degree(case):
    name, (text, expected_raw, expected_amounts) = case
    grammar = GRAMMARS[name]
    reading = grammar.parse(text)
    assert reading.raw == expected_raw
    assert reading.amounts == expected_amounts
    assert reference_readings(grammar, text) == {(expected_raw, expected_amounts)}


@some
@given(
    names.flatmap(lambda n: st.tuples(st.just(n), quantities(GRAMMARS[n]), conjuncts(GRAMMARS[n])))
)
def test_a_quantity_joins_degree_words_on_other_axes(case):
    name, (text, expected_raw, amounts), conjunct = case
    grammar, vocabulary = GRAMMARS[name], VOCABULARIES[name]
    axis = next(i for i, a in enumerate(amounts) if a is not None)
    assume(not any(conjunct.raw[axis : axis + 1]) and any(conjunct.raw))
    assume(not vocabulary.run_together(["and", *conjunct.pieces]))
    reading = grammar.parse(f"{text} and {conjunct.text}")
    assert reading.raw == tuple(a + b for a, b in zip(expected_raw, conjunct.raw))
    assert reading.amounts == amounts
