"""Refusals that help: meaning-aware suggestions for unknown words, and what fits at the column."""

from __future__ import annotations

import pytest

import adverbs

FETCH = adverbs.load_grammar("fetch-slide")
BALL = adverbs.load_grammar("ball-throw")


def refused(grammar, text: str) -> adverbs.PhraseError:
    with pytest.raises(adverbs.PhraseError) as caught:
        grammar.parse(text)
    error = caught.value
    assert 1 <= error.column <= len(text)
    return error


@pytest.mark.parametrize(
    "grammar, text, column, suggestions",
    [
        (FETCH, "a little higer", 10, ("higher",)),
        (FETCH, "a tuch higher", 3, ("a touch",)),
        (FETCH, "to the lfet", 8, ("to the left",)),
        (FETCH, "closr to the robot", 1, ("closer to the robot",)),
        (BALL, "lowr", 1, ("lower",)),
        (BALL, "ltaer", 1, ("later",)),
        (BALL, "sligthly faster", 1, ("slightly",)),
    ],
)
def test_a_close_whole_entry_that_fits_is_suggested(grammar, text, column, suggestions):
    error = refused(grammar, text)
    assert isinstance(error, adverbs.UnknownWordError)
    assert (error.column, error.suggestions) == (column, suggestions)
    assert "did you mean" in error.message


@pytest.mark.parametrize(
    "text",
    [
        "loger",  # 'lower' and 'longer' would move the puck opposite ways
        "a lit higher",  # 'a bit' and 'a lot' are degree words of different sizes
        "tooo high",  # 'too' flips the direction: a wrong guess would reverse the meaning
        "nto lower",  # 'not' likewise
    ],
)
def test_no_suggestion_when_a_wrong_guess_could_reverse_or_rescale_the_meaning(text):
    error = refused(FETCH, text)
    assert isinstance(error, adverbs.UnknownWordError) and error.suggestions == ()
    assert "here fits" in error.message


def test_suggestions_never_include_a_word_of_another_skill_or_a_part_of_an_entry():
    error = refused(BALL, "fastre and higehr")
    assert error.suggestions == ("faster",)
    for text in ("the", "to"):
        assert text not in refused(FETCH, "to the lfet").suggestions


@pytest.mark.parametrize(
    "grammar, text, hint",
    [
        (FETCH, "higher and a bit", "'a bit' goes before the direction, or after it"),
        (FETCH, "much", "'much' goes before the direction"),
        (FETCH, "by a lot higher", "'by a lot' goes after the direction"),
        (
            FETCH,
            "it was higher",
            "'it was' describes what happened: follow it with 'too ...' or 'short'",
        ),
        (FETCH, "high", "'high' is said after 'too', 'less' or 'not as'"),
        (BALL, "higher and too fast", "say what went wrong first"),
    ],
)
def test_a_refusal_says_what_kind_of_word_fits(grammar, text, hint):
    assert hint in refused(grammar, text).message


@pytest.mark.parametrize(
    "grammar, text, column, reason",
    [
        (FETCH, "not higher", 1, "negation names no displacement"),
        (FETCH, "higher and not lower", 12, "negation names no displacement"),
        (FETCH, "closer", 1, "'closer to the robot'"),
        (FETCH, "3 degrees to the left", 3, "no unit of fetch-slide (units here: m, cm"),
        (BALL, "twice as fast", 1, "a multiple names no direction"),
        (FETCH, "again", 1, "compares with that one, and none was given"),
        (FETCH, "the opposite way", 1, "refers to the last correction"),
    ],
)
def test_refused_words_give_their_reason_at_their_column(grammar, text, column, reason):
    error = refused(grammar, text)
    assert error.column == column and reason in error.message


@pytest.mark.parametrize("text", ["higher sory lower", "higher, actualy lower", "reverce that"])
def test_no_guess_takes_back_what_was_said(text):
    # A repair marker or "reverse that" guessed from a typo would discard or reverse a step.
    assert refused(FETCH, text).suggestions == ()
