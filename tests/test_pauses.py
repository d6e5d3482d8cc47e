"""An ellipsis between words is a pause, read as a comma; at the end of a phrase it is trailing
punctuation. Columns stay those of the text as typed."""

from __future__ import annotations

import pytest

import adverbs
from adverbs import load_grammar
from adverbs.parsing.pieces import pause_spans, pauses_as_commas
from adverbs.parsing.reference import readings


@pytest.fixture(scope="module")
def grammar():
    return load_grammar("ball-throw")


@pytest.mark.parametrize(
    "text, spans",
    [
        ("higher... no, lower", [(6, 9)]),
        ("higher … lower", [(7, 8)]),
        ("higher..", []),
        ("higher...!", []),
        ("...higher", []),
        ("higher. lower", []),
        ("a... b.... c", [(1, 4), (6, 10)]),
    ],
)
def test_a_pause_is_two_marks_or_more_between_words(text, spans):
    assert pause_spans(text) == spans
    assert len(pauses_as_commas(text)) == len(text)


def test_a_pause_reads_as_a_comma_in_both_parsers(grammar):
    for text, comma in [
        ("higher... no, lower", "higher, no, lower"),
        ("lower… much lower", "lower, much lower"),
        ("faster .... and higher", "faster, and higher"),
    ]:
        assert grammar.parse(text).raw == grammar.parse(comma).raw
        assert readings(grammar, text) == readings(grammar, comma)


def test_a_pause_at_the_end_is_punctuation(grammar):
    assert grammar.parse("a bit higher...").raw == grammar.parse("a bit higher").raw


def test_an_error_after_a_pause_names_the_ellipsis_as_typed(grammar):
    with pytest.raises(adverbs.AdverbError) as caught:
        grammar.parse("a bit.. higher")
    assert caught.value.column == 6
    assert "'..'" in str(caught.value)


@pytest.mark.parametrize(
    "text", ["higher" + "." * 9990 + "x", "higher" + ". " * 4990 + "x", "a.." * 3333, "…" * 10_000]
)
def test_long_runs_of_marks_get_an_answer(grammar, text):
    try:
        grammar.parse(text)
    except adverbs.AdverbError as error:
        assert 1 <= error.column <= len(text)
