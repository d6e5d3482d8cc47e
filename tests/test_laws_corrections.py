"""Laws of the correction patterns, as hypothesis properties: degree words after the direction,
"too", "less", "very", fillers, frames, contrast, descriptions followed by commands.

Expected vectors come from the lexicon entries (:mod:`adverbs.testing`) and from the law being
stated, never from the parser; the reference CKY parser is a second oracle on descriptions.
"""

from __future__ import annotations

from dataclasses import replace
from fractions import Fraction

import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

import adverbs
from adverbs import ContradictionError, load_grammar
from adverbs.parsing.reference import meanings as reference_meanings
from adverbs.testing import Vocabulary, conjuncts, descriptions, phrases

GRAMMARS = {name: load_grammar(name) for name in ("ball-throw", "fetch-slide", "fetch-place")}
VOCABULARIES = {name: Vocabulary.from_grammar(grammar) for name, grammar in GRAMMARS.items()}
names = st.sampled_from(sorted(GRAMMARS))
some = settings(max_examples=80, deadline=None)


def raw(grammar, text: str) -> tuple[Fraction, ...]:
    return grammar.parse(text).raw


def negated(values) -> tuple[Fraction, ...]:
    return tuple(-value for value in values)


def both_ways(vocabulary: Vocabulary) -> list[tuple[str, Fraction]]:
    """Degree words that may stand before the direction and after it, with their scale in front."""
    after = dict(vocabulary.post_degrees)
    return [(word, scale) for word, scale in vocabulary.degrees if word in after]


# Degree words after the direction --------------------------------------------------------


@some
@given(
    names.flatmap(
        lambda n: st.tuples(
            st.just(n),
            conjuncts(GRAMMARS[n], after=False),
            st.sampled_from(both_ways(VOCABULARIES[n])),
        )
    )
)
def test_a_degree_word_after_the_direction_means_what_it_means_before_it(case):
    name, conjunct, (word, scale) = case
    grammar, vocabulary = GRAMMARS[name], VOCABULARIES[name]
    before = replace(conjunct, degrees=(word, *conjunct.degrees))
    after = replace(conjunct, after=(word,))
    assume(not vocabulary.run_together(before.pieces) and not vocabulary.run_together(after.pieces))
    expected = tuple(scale * value for value in conjunct.raw)
    assert raw(grammar, after.text) == raw(grammar, before.text) == expected


@some
@given(
    names.flatmap(
        lambda n: st.tuples(
            st.just(n),
            phrases(
                GRAMMARS[n],
                max_conjuncts=3,
                verbs=False,
                endings=False,
                after=False,
                restating=False,
            ),
            st.sampled_from(both_ways(VOCABULARIES[n])),
        )
    )
)
def test_a_degree_word_after_the_direction_binds_tighter_than_and(case):
    name, phrase, (word, scale) = case
    grammar, vocabulary = GRAMMARS[name], VOCABULARIES[name]
    last = phrase.conjuncts[-1]
    changed = replace(phrase, conjuncts=(*phrase.conjuncts[:-1], replace(last, after=(word,))))
    assume(not vocabulary.run_together(changed.pieces))
    expected = tuple(a + (scale - 1) * b for a, b in zip(phrase.raw, last.raw))
    assume(any(expected))
    assert raw(grammar, changed.text) == expected


# "too", "less", "not as", "very" ---------------------------------------------------------


def _commands_for_positives(vocabulary: Vocabulary) -> list[tuple[str, str, tuple]]:
    """(positive form, command with the same displacement, displacement)."""
    commands = {}
    for text, shift in vocabulary.adverbs:
        commands.setdefault(shift, text)
    return [
        (text, commands[shift], shift) for text, shift in vocabulary.positives if shift in commands
    ]


@some
@given(
    names.flatmap(
        lambda n: st.tuples(
            st.just(n),
            st.sampled_from(_commands_for_positives(VOCABULARIES[n])),
            st.sampled_from([("", Fraction(1))] + list(VOCABULARIES[n].degrees)),
        )
    )
)
def test_too_x_is_minus_x_at_the_same_degree(case):
    name, (positive, command, shift), (degree, scale) = case
    grammar, vocabulary = GRAMMARS[name], VOCABULARIES[name]
    too = [word for word, value in vocabulary.too if value == -1]
    described = " ".join(p for p in (degree, too[0], positive) if p)
    commanded = " ".join(p for p in (degree, command) if p)
    assume(not vocabulary.run_together([p for p in (degree, too[0], positive) if p]))
    assume(not vocabulary.run_together([p for p in (degree, command) if p]))
    assert (
        raw(grammar, described)
        == negated(raw(grammar, commanded))
        == negated(tuple(scale * value for value in shift))
    )


def _both_forms(vocabulary: Vocabulary) -> list[str]:
    """Words that are a command and a positive form with one displacement ("to the left")."""
    commands = dict(vocabulary.adverbs)
    return sorted(text for text, shift in vocabulary.positives if commands.get(text) == shift)


@some
@given(
    names.flatmap(
        lambda n: st.tuples(
            st.just(n),
            st.sampled_from(_both_forms(VOCABULARIES[n])),
            st.sampled_from([("", Fraction(1))] + list(VOCABULARIES[n].degrees)),
        )
    )
)
def test_less_x_is_minus_more_x(case):
    name, word, (degree, _) = case
    grammar, vocabulary = GRAMMARS[name], VOCABULARIES[name]
    less = " ".join(p for p in (degree, "less", word) if p)
    more = " ".join(p for p in (degree, "more", word) if p)
    assume(not vocabulary.run_together(less.split()) and not vocabulary.run_together(more.split()))
    assert raw(grammar, less) == negated(raw(grammar, more))


@pytest.mark.parametrize("name", sorted(GRAMMARS))
def test_not_as_and_not_quite_as_flip_bare_and_small(name):
    grammar = GRAMMARS[name]
    for positive, _command, shift in _commands_for_positives(VOCABULARIES[name]):
        assert raw(grammar, f"not as {positive}") == negated(shift), positive
        assert raw(grammar, f"not quite as {positive}") == negated(tuple(v / 2 for v in shift)), (
            positive
        )


@some
@given(
    names.flatmap(
        lambda n: st.tuples(
            st.just(n),
            conjuncts(GRAMMARS[n], after=False, flips=False),
            st.sampled_from(VOCABULARIES[n].intensifiers),
            st.sampled_from(VOCABULARIES[n].degrees),
        )
    )
)
def test_very_leaves_a_degree_word_as_it_is(case):
    name, conjunct, (very, _), (degree, _) = case
    grammar, vocabulary = GRAMMARS[name], VOCABULARIES[name]
    plain = replace(conjunct, degrees=(degree, *conjunct.degrees))
    stressed = replace(conjunct, degrees=(very, degree, *conjunct.degrees))
    assume(
        not vocabulary.run_together(stressed.pieces) and not vocabulary.run_together(plain.pieces)
    )
    assert raw(grammar, stressed.text) == raw(grammar, plain.text)


def test_very_slightly_is_small_and_very_much_is_large():
    grammar = GRAMMARS["fetch-slide"]
    assert raw(grammar, "very slightly higher") == (1, 0)
    assert raw(grammar, "very much higher") == (3, 0)


# Fillers and frames ------------------------------------------------------------------------


@some
@given(
    names.flatmap(
        lambda n: st.tuples(
            st.just(n),
            phrases(GRAMMARS[n], endings=False),
            st.sampled_from(VOCABULARIES[n].fillers),
            st.sampled_from(["start", "start,", "end", "end,", "after coordinator"]),
        )
    )
)
def test_fillers_never_change_a_vector(case):
    name, phrase, filler, where = case
    grammar, vocabulary = GRAMMARS[name], VOCABULARIES[name]
    pieces = phrase.pieces
    if where.startswith("start"):
        text = f"{filler}{',' if where.endswith(',') else ''} {phrase.text}"
        pieces = [filler, *pieces]
    elif where.startswith("end"):
        text = f"{phrase.text}{',' if where.endswith(',') else ''} {filler}"
        pieces = [*pieces, filler]
    else:
        assume(len(phrase.conjuncts) > 1)
        first = replace(phrase, conjuncts=phrase.conjuncts[:1], coordinators=())
        rest = replace(
            phrase, verb=None, conjuncts=phrase.conjuncts[1:], coordinators=phrase.coordinators[1:]
        )
        coordinator = phrase.coordinators[0]
        joined = coordinator if coordinator.startswith(",") else " " + coordinator
        text = f"{first.text}{joined} {filler} {rest.text}"
        pieces = [*first.pieces, coordinator, filler, *rest.pieces]
    assume(not vocabulary.run_together(pieces))
    assume(filler.lower().split()[0] not in {"no", "not"} or where.startswith("start"))
    assert raw(grammar, text) == phrase.raw


@some
@given(names.flatmap(lambda n: descriptions(GRAMMARS[n]).map(lambda d: (n, d))))
def test_descriptions_denote_their_fix_and_a_frame_adds_nothing(case):
    name, phrase = case
    grammar = GRAMMARS[name]
    assert raw(grammar, phrase.text) == phrase.raw
    assert reference_meanings(grammar, phrase.text) == {phrase.raw}
    if phrase.frame:
        assert raw(grammar, replace(phrase, frame=None).text) == phrase.raw


# Contrast, and commands after descriptions --------------------------------------------------


def _opposites(vocabulary: Vocabulary) -> list[tuple[str, str]]:
    by_shift = {}
    for text, shift in vocabulary.adverbs:
        by_shift.setdefault(shift, text)
    return [
        (text, by_shift[negated(shift)])
        for text, shift in vocabulary.adverbs
        if negated(shift) in by_shift
    ]


@some
@given(
    names.flatmap(
        lambda n: st.tuples(
            st.just(n),
            st.sampled_from(_opposites(VOCABULARIES[n])),
            st.sampled_from([", not", " not", ", but not", " rather than", " instead of"]),
            st.sampled_from([("", Fraction(1))] + list(VOCABULARIES[n].degrees)),
        )
    )
)
def test_contrast_with_the_opposite_is_the_assertion_alone(case):
    name, (word, opposite), contrast, (degree, _) = case
    grammar, vocabulary = GRAMMARS[name], VOCABULARIES[name]
    asserted = f"{degree} {word}".strip()
    assume(not vocabulary.run_together(asserted.split()))
    assert raw(grammar, f"{asserted}{contrast} {opposite}") == raw(grammar, asserted)


@pytest.mark.parametrize(
    "text, column",
    [
        ("higher, not to the left", 13),
        ("a little higher, not higher", 22),
        ("left not higher and up", 10),
    ],
)
def test_contrast_with_anything_but_the_opposite_is_refused_with_a_column(text, column):
    with pytest.raises(ContradictionError) as caught:
        GRAMMARS["fetch-slide"].parse(text)
    assert caught.value.column == column and "opposite" in caught.value.message


@some
@given(
    names.flatmap(
        lambda n: st.tuples(
            st.just(n),
            descriptions(GRAMMARS[n], max_conjuncts=1),
            conjuncts(GRAMMARS[n], flips=False),
        )
    )
)
def test_a_command_after_a_description_wins_where_they_agree_and_is_refused_where_they_do_not(case):
    name, described, command = case
    grammar, vocabulary = GRAMMARS[name], VOCABULARIES[name]
    text = f"{described.text}, {command.text}"
    assume(not vocabulary.run_together([*described.pieces, ",", *command.pieces]))
    fix, order = described.raw, command.raw
    if any(a and b and (a > 0) != (b > 0) for a, b in zip(fix, order)):
        with pytest.raises(ContradictionError):
            grammar.parse(text)
    else:
        assert raw(grammar, text) == tuple(b if b else a for a, b in zip(fix, order))


# The shortcut for plain text and the typed tokens agree ----------------------------------------


@some
@given(
    names.flatmap(
        lambda n: st.tuples(
            st.just(n),
            st.one_of(phrases(GRAMMARS[n]), descriptions(GRAMMARS[n])),
            st.lists(st.sampled_from(VOCABULARIES[n].fillers), max_size=2),
            st.sampled_from(["", ",", ", ,"]),
        )
    )
)
def test_the_shortcut_for_plain_text_gives_what_the_typed_tokens_give(case):
    name, phrase, fillers, comma = case
    grammar = GRAMMARS[name]
    text = (
        " ".join([*fillers, phrase.text]).replace(" ", f"{comma} ", 1) if fillers else phrase.text
    )
    try:
        checked = grammar._shift_checked(text, None)
    except adverbs.PhraseError as error:
        with pytest.raises(type(error)):
            grammar._shift(text, None)
    else:
        assert grammar._shift(text, None) == checked
