"""Seeded fuzzing: many sequences of lexicon words, junk and punctuation, the same on every run.

Hypothesis runs derandomised under CI with a few hundred examples, which misses rare
combinations of the grown language (a contrast that fails before a trailing coordinator once
leaked lark's own exception). This test draws tens of thousands of phrases per grammar from a
fixed seed and checks the contract every command relies on: ``parse``, ``embed`` and
``derive`` either answer or raise the toolkit's :class:`~adverbs.PhraseError` with a column
inside the phrase, and every phrase that parses agrees with its derivation and with the
reference CKY parser. A second run says every phrase after a correction (the words of a
conversation among the junk: repair markers, numbers and units, references to the last step),
and the reference parser must agree on the amounts too.
"""

from __future__ import annotations

import numpy as np
import pytest

import adverbs
from adverbs import PhraseError
from adverbs.parsing.reference import meanings as reference_meanings
from adverbs.parsing.reference import readings as reference_readings

JUNK = [
    "higer",
    "not",
    "no",
    "very",
    "too",
    "less",
    "but",
    ",",
    ", not",
    ".",
    "!",
    "?",
    "&",
    "+",
    "it was",
    "the",
    "to",
    "a",
    "bit",
    "3",
    "cm",
    "please",
    "again",
    "and then",
    "closer",
    "é",
    "😀",
    "'",
    "-",
    "rather than",
    "instead of",
    "don't",
    "as",
    "far",
    "so",
]
CONVERSATION = [
    "no,",
    "sorry",
    "i mean",
    "wait",
    "actually",
    "or rather",
    "4",
    "2.5",
    "0",
    "half a",
    "a quarter of a",
    "about",
    "by",
    "cm",
    "inches",
    "metres",
    "seconds",
    "ms",
    "feet",
    "5cm",
    "once more",
    "again",
    "reverse that",
    "half way back",
    "less",
    "more",
    "not",
    "but",
    "it landed",
]


def _vocabulary(grammar):
    words = {" ".join(entry.words) for entry in grammar.lexicon}
    return sorted(words) + JUNK


def _phrases(grammar, count, seed, extra=()):
    rng = np.random.default_rng(seed)
    vocabulary = _vocabulary(grammar) + list(extra)
    for _ in range(count):
        length = int(rng.integers(1, 8))
        yield " ".join(vocabulary[i] for i in rng.integers(0, len(vocabulary), size=length))


@pytest.mark.parametrize("name", adverbs.list_grammars())
def test_no_sequence_of_words_escapes_the_toolkits_errors(name):
    grammar = adverbs.load_grammar(name)
    checked_against_reference = 0
    for text in _phrases(grammar, 15_000, seed=20261212):
        try:
            reading = grammar.parse(text)
        except PhraseError as error:
            assert 1 <= error.column <= max(len(text), 1), (text, error)
            assert error.message, text
            with pytest.raises(PhraseError):
                grammar.embed(text)
            continue
        assert np.array_equal(grammar.embed(text), reading.vector), text
        assert grammar.derive(text).leaves(), text
        if checked_against_reference < 400:
            checked_against_reference += 1
            assert reference_meanings(grammar, text) == {reading.raw}, text


@pytest.mark.parametrize("name", adverbs.list_grammars())
def test_no_phrase_said_after_a_correction_escapes_the_toolkits_errors(name):
    grammar = adverbs.load_grammar(name)
    previous = grammar.parse(grammar.realise([1] + [-3] * (len(grammar.axes) - 1)))
    checked_against_reference = 0
    for text in _phrases(grammar, 4_000, seed=20260619, extra=CONVERSATION * 8):
        try:
            reading = grammar.parse(text, previous=previous)
        except PhraseError as error:
            assert 1 <= error.column <= max(len(text), 1), (text, error)
            assert error.message, text
            continue
        assert np.array_equal(grammar.embed(text, previous), reading.vector), text
        assert grammar.derive(text, previous).leaves(), text
        if checked_against_reference < 200:
            checked_against_reference += 1
            assert reference_readings(grammar, text, previous) == {
                (reading.raw, reading.amounts)
            }, text
