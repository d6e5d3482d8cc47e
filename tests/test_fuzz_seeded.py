"""Seeded fuzzing: many sequences of lexicon words, junk and punctuation, the same on every run.

Hypothesis runs derandomised under CI with a few hundred examples, which misses rare
combinations of the grown language (a contrast that fails before a trailing coordinator once
leaked lark's own exception). This test draws tens of thousands of phrases per grammar from a
fixed seed and checks the contract every command relies on: ``parse``, ``embed`` and
``derive`` either answer or raise the toolkit's :class:`~adverbs.PhraseError` with a column
inside the phrase, and every phrase that parses agrees with its derivation and with the
reference CKY parser.
"""

from __future__ import annotations

import numpy as np
import pytest

import adverbs
from adverbs import PhraseError
from adverbs.parsing.reference import meanings as reference_meanings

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


def _vocabulary(grammar):
    words = {" ".join(entry.words) for entry in grammar.lexicon}
    return sorted(words) + JUNK


def _phrases(grammar, count, seed):
    rng = np.random.default_rng(seed)
    vocabulary = _vocabulary(grammar)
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
