r"""From text to readings: typed tokens, an LALR(1) table over category terminals, exact meanings.

The pipeline of :meth:`Grammar.parse`:

1. **Tokens** (:mod:`adverbs.parsing.tokens`). The longest match of the text's pieces against the
   lexicon's words, ignoring case and spacing; nothing is ever skipped. Fillers are dropped,
   and each word's categories are narrowed by the word after it (:mod:`adverbs.parsing.tagging`).
2. **Derivation** (:mod:`adverbs.parsing.table`, :mod:`adverbs.parsing.driver`). The
   lexicon's categories are closed under the combinators, which gives a context-free grammar
   whose nonterminals *are* categories; lark builds its LALR(1) table with ``strict=True``, so
   a lexicon whose categories would make the grammar ambiguous is refused at load time. The
   driver runs that table and applies each rule's meaning on reduction: no tree is built on the
   hot path; the derivation of a reading is rebuilt on demand through lark.
3. **Meaning.** The root's displacement, exact; normalised only there.

Plain ASCII text takes a shortcut for step 1 (lower case, split at spaces and commas); anything
it does not accept goes through the typed tokens, which also produce every error, so both give
the same answer.

The language of a grammar is that of its categories: a degree word ``(S\S)/(S\S)`` takes a plain
``S\S``, and coordination yields ``(S\S)[conj]``, so a degree word binds tighter than "and";
the verb ``S`` takes either (``S  S\S => S``); coordination is left-branching
(``X[conj] conj X``). These categories give every phrase one derivation, and the LALR(1) table
proves it for any lexicon a grammar file defines, or the file is refused.
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np

from adverbs.errors import AdverbError, CancelledPhraseError, ContradictionError, PhraseError
from adverbs.grammar.lexicon import Lexicon
from adverbs.language.categories import ADVERB, CONJ, CONTRAST, S
from adverbs.language.derivation import Derivation, describe_meaning
from adverbs.language.semantics import SCALE_OF_MAXIMUM, MeaningError, Scale, Shift, normalize
from adverbs.parsing.diagnostics import Diagnosis
from adverbs.parsing.driver import FAILED, drive, total, working_meaning
from adverbs.parsing.table import ParseTable
from adverbs.parsing.tagging import looks_right
from adverbs.parsing.tokens import (
    COMMA,
    CONTRASTING,
    COORDINATOR,
    ENTRY,
    MAX_CHARACTERS,
    MAX_TOKENS,
    OTHER,
    VERB,
    Token,
    Tokenizer,
    tag,
)

__all__ = ["Grammar", "Reading", "RealiseError", "Token", "PhraseTypeError"]


class Reading:
    """One reading of a phrase: exact raw vector, normalised vector, meaning, derivation."""

    __slots__ = ("grammar", "phrase", "shift", "_raw", "_derivation")

    def __init__(self, grammar: Grammar, phrase: str, shift: Shift):
        self.grammar = grammar
        self.phrase = phrase
        self.shift = shift
        self._raw: tuple[Fraction, ...] | None = None
        self._derivation: Derivation | None = None

    @property
    def raw(self) -> tuple[Fraction, ...]:
        if self._raw is None:
            self._raw = self.shift.raw
        return self._raw

    @property
    def normalized(self) -> tuple[Fraction, ...]:
        return normalize(self.raw)

    @property
    def vector(self) -> np.ndarray:
        return _vector(self.shift)

    @property
    def meaning(self) -> str:
        return describe_meaning(self.shift, self.grammar.axes, self.grammar.poles)

    @property
    def derivation(self) -> Derivation:
        if self._derivation is None:
            self._derivation = self.grammar.derive(self.phrase)
        return self._derivation

    def to_json(self) -> dict:
        return {
            "phrase": self.phrase,
            "axes": list(self.grammar.axes),
            "raw": [str(value) for value in self.raw],
            "normalized": [str(value) for value in self.normalized],
            "vector": [float(value) for value in self.vector],
            "meaning": self.meaning,
            "derivation": self.derivation.to_json(),
        }

    def __repr__(self) -> str:
        return f"Reading({self.phrase!r}, meaning={self.meaning!r})"


def _vector(shift: Shift) -> np.ndarray:
    scale = SCALE_OF_MAXIMUM * shift.denominator
    return np.array(
        [-1.0 if n <= -scale else 1.0 if n >= scale else n / scale for n in shift.numerators],
        dtype=np.float64,
    )


class Grammar:
    """A skill's adverb grammar, ready to parse. Build it with :func:`adverbs.load_grammar`.

    Attributes
    ----------
    name : str
    axes : tuple of str
        The order of every vector.
    poles : dict
        Axis -> (positive pole word, negative pole word).
    verbs : tuple of str
        The skill verbs (with their objects) the grammar accepts.
    lexicon : tuple of Entry
        Every entry, each with ``words``, ``category``, ``meaning`` and ``source`` (path, line).
    fillers : tuple of str
        Words that add nothing and are dropped ("please", "can you").
    start_categories : tuple of Category
        The root categories a complete phrase may have.
    coordinable : tuple of Category
        The categories a coordinator joins.
    sources : tuple of str
        The files the grammar was assembled from.
    """

    def __init__(self, lexicon: Lexicon):
        self._lexicon = lexicon
        self.name = lexicon.name
        self.axes = lexicon.axes
        self.poles = dict(lexicon.poles)
        self.verbs = lexicon.verbs
        self.lexicon = tuple(lexicon.entries)
        self.fillers = tuple(sorted(" ".join(words) for words in lexicon.fillers))
        self.coordinable = lexicon.coordinable
        self.sources = lexicon.sources
        self.trailing = lexicon.trailing
        self._table = table = ParseTable(lexicon)
        self.start_categories = table.roots
        self.cfg_text = table.cfg_text
        self._axis_count = len(lexicon.axes)
        self._end = table.end_terminal
        classes = table.tagger.classes
        self._payloads = {words: self._payload(entries) for words, entries in classes.items()}
        self._tokens = Tokenizer(
            lexicon, classes, lambda entries: self._payloads[entries[0].words], self._end
        )
        self._diagnosis = Diagnosis(self)

    def _payload(self, entries) -> tuple:
        """What the tokens carry for a class: its terminal after each possible next terminal and
        the driver's value for each terminal it may take (see :mod:`adverbs.parsing.tokens`)."""
        tagger = self._table.tagger
        categories = tuple(entry.category for entry in entries)
        choose = tagger.choose[categories]

        def value(terminal):
            values = [
                working_meaning(next(e for e in entries if e.category == c).meaning)
                for c in tagger.terminal_sets[terminal]
            ]
            return values[0] if len(values) == 1 else tuple(values)

        outputs = sorted(set(choose))
        values = {terminal: value(terminal) for terminal in outputs}
        words = entries[0].words
        role = (
            COMMA
            if len(words) == 1 and not words[0].isalnum() and CONJ in categories
            else COORDINATOR
            if CONJ in categories
            else CONTRASTING
            if CONTRAST in categories
            else VERB
            if S in categories
            else OTHER
        )
        if len(outputs) == 1:
            return (outputs[0], values[outputs[0]], ENTRY, entries, None, None, role)
        return (-1, None, ENTRY, entries, choose, values, role)

    # ------------------------------------------------------------------ tokens
    def tokenize(self, text: str) -> list[Token]:
        """Typed tokens by longest match, with 1-based columns (see :mod:`adverbs.parsing.tokens`);
        when the phrase parses, each entry token's ``entry`` is the one its reading uses."""
        text = _as_text(text)
        tokens = self._tokens.tokenize(text)
        try:
            leaves = self.derive(text).leaves()
        except AdverbError:
            return tokens
        by_column = {leaf.column: leaf for leaf in leaves}
        for token in tokens:
            leaf = by_column.get(token.column)
            if leaf is not None and token.entries:
                token.entry = next(
                    (e for e in token.entries if e.category == leaf.category), token.entry
                )
        return tokens

    def _terminals(self, tokens, prefer_right: bool = False) -> list[int]:
        """The terminal ids of entry tokens; ``prefer_right`` takes every token's right-looking
        category where it has one (to find the best place to report an error)."""
        terminals = [payload[0] for payload in tag([t.payload for t in tokens], self._end)]
        if prefer_right:
            tagger = self._table.tagger
            for index, token in enumerate(tokens):
                right = [c for c in token.categories if looks_right(c)]
                if right:
                    terminals[index] = tagger.terminal_id[(right[0],)]
        return terminals

    def _outcome(self, payloads) -> tuple[bool, int]:
        """Whether entry payloads parse, or where they stop (:data:`~adverbs.parsing.driver.FAILED`
        when they parse but their meanings do not go together)."""
        ok, value = drive(self._table, tag(payloads, self._end))
        return (True, len(payloads)) if ok else (False, value)

    # ------------------------------------------------------------------ parsing
    def _shift(self, text) -> Shift:
        """The displacement of a phrase, or the phrase's error raised (the hot path)."""
        tokens = self._tokens
        if text.__class__ is str and len(text) <= MAX_CHARACTERS:
            body = text.rstrip(tokens.strip)
            tagged = tokens.fast_tokens(body) if body.isascii() else None
            if tagged and len(tagged) <= MAX_TOKENS:
                ok, value = drive(self._table, tagged)
                if ok:
                    shift = total(value, self._axis_count)
                    if shift is not None and any(shift.numerators):
                        return shift
        return self._shift_checked(_as_text(text))

    def _checked_tokens(self, text: str) -> list[Token]:
        tokens = self._tokens.significant_tokens(text)
        fault = self._diagnosis.lexical(text, tokens)
        if fault is not None:
            raise fault
        return tokens

    def _shift_checked(self, text: str) -> Shift:
        """The displacement of a phrase through typed tokens, with every check and error."""
        tokens = self._checked_tokens(text)
        ok, value = drive(self._table, tag([token.payload for token in tokens], self._end))
        if not ok:
            if value == FAILED:
                self._derive(text, tokens)
            raise self._diagnosis.syntax(text, tokens)
        shift = total(value, self._axis_count)
        if shift is None or shift.is_zero:
            raise CancelledPhraseError(
                "the phrase asks for no change: its displacement is zero on every axis"
                if shift is not None
                else "a verb alone asks for no change",
                text,
                1,
            )
        return shift

    def parse(self, text: str) -> Reading:
        """The reading of ``text``; raises a :class:`~adverbs.errors.PhraseError` subclass."""
        return Reading(self, text, self._shift(text))

    def parse_all(self, text: str) -> list[Reading]:
        """Every reading with a distinct meaning (the grammar is LALR(1), so there is one)."""
        return [self.parse(text)]

    def embed(self, text: str) -> np.ndarray:
        """The normalised vector of ``text`` (what groundings consume)."""
        return _vector(self._shift(text))

    def derive(self, text: str) -> Derivation:
        """The derivation tree of ``text``."""
        text = _as_text(text)
        tokens = self._checked_tokens(text)
        ok, value = drive(self._table, tag([token.payload for token in tokens], self._end))
        if not ok and value != FAILED:
            raise self._diagnosis.syntax(text, tokens)
        return Derivation(self._derive(text, tokens), self.axes, self.poles)

    def _derive(self, text: str, tokens):
        try:
            tree = self._table.derive(tokens, self._terminals(tokens), text)
        except MeaningError as error:
            raise ContradictionError(error.message, text, getattr(error, "column", 1)) from None
        if tree is None:
            raise self._diagnosis.syntax(text, tokens)
        return tree

    # ------------------------------------------------------------------ realising
    def realise(self, raw) -> str:
        """A canonical phrase whose raw vector is ``raw`` (ints in -3..3 per axis, not all 0)."""
        values = list(raw)
        if len(values) != len(self.axes):
            raise RealiseError(
                f"expected {len(self.axes)} values (axes {', '.join(self.axes)}), got {len(values)}"
            )
        if any(isinstance(v, bool) or int(v) != v or not -3 <= v <= 3 for v in values) or not any(
            values
        ):
            raise RealiseError(
                f"each value must be an integer in -3..3 and not all zero, got {values}"
            )
        small = self._degree_word(Fraction(1, 2))
        large = self._degree_word(Fraction(3, 2))
        parts = []
        for axis, value in zip(self.axes, values):
            if not value:
                continue
            positive, negative = self.poles[axis]
            word = positive if value > 0 else negative
            degree = {1: small, 2: None, 3: large}[abs(int(value))]
            parts.append(f"{degree} {word}" if degree else word)
        return " and ".join(parts)

    def _degree_word(self, value: Fraction) -> str:
        for entry in self.lexicon:
            if (
                entry.kind == "degree"
                and isinstance(entry.meaning, Scale)
                and entry.meaning.value == value
                and entry.category == ADVERB / ADVERB
            ):
                return entry.text
        raise RealiseError(f"the grammar has no degree word of scale {value}")

    def __repr__(self) -> str:
        return f"Grammar({self.name!r}, axes={self.axes})"


class RealiseError(AdverbError, ValueError):
    """A raw vector that no canonical phrase realises."""


def _as_text(text) -> str:
    if isinstance(text, str):
        return text
    if isinstance(text, (bytes, bytearray)):
        return bytes(text).decode("utf-8", errors="replace")
    raise PhraseTypeError(f"a phrase must be text, not {type(text).__name__}", "", 1)


class PhraseTypeError(PhraseError):
    """A phrase that is not text at all."""
