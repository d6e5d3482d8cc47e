r"""From text to readings: typed tokens, an LALR(1) table over category terminals, exact meanings.

The pipeline of :meth:`Grammar.parse`:

1. **Tokens** (:mod:`adverbs.parsing.tokens`). The longest match of the text's pieces against the
   lexicon's words, ignoring case and spacing; nothing is ever skipped. A quantity ("4 cm") is
   one token (:mod:`adverbs.parsing.quantities`). Fillers are dropped, and each word's
   categories are narrowed by the word after it (:mod:`adverbs.parsing.tagging`).
2. **Derivation** (:mod:`adverbs.parsing.table`, :mod:`adverbs.parsing.driver`). The lexicon's
   categories are closed under the combinators, which gives a context-free grammar whose
   nonterminals *are* categories; lark builds its LALR(1) table with ``strict=True``, so a
   lexicon whose categories would make the grammar ambiguous is refused at load time. The
   driver runs that table and applies each rule's meaning on reduction: no tree is built on the
   hot path. A phrase with a quantity, a reference to the last step or a repair is checked by
   the same loop and given its meaning through its derivation (lark's tree, the semantic
   functions of :mod:`adverbs.language`), the same derivation :meth:`Grammar.derive` prints.
3. **Meaning.** The root's displacement, exact; normalised only there.

**Context.** ``parse(text, previous=...)`` reads ``text`` after the correction ``previous``:
a :class:`~adverbs.parsing.reading.Reading` (of this grammar's axes), or a phrase, which is
parsed first. A phrase that refers to the last step ("once more", "reverse that", "half way
back", "a bit less", "too far" after a step) resolves against it; any other phrase means what
it means alone. ``text`` may be an :class:`~adverbs.parsing.reading.Utterance`, which carries
its own ``previous``. A phrase that needs a last step and has none is refused with
:class:`~adverbs.errors.MissingContextError`, at the words that need it.

Plain ASCII text takes a shortcut for step 1 (lower case, split at spaces and commas); anything
it does not accept goes through the typed tokens, which also produce every error, so both give
the same answer.
"""

from __future__ import annotations

import numpy as np

from adverbs.errors import (
    CancelledPhraseError,
    ContradictionError,
    MissingContextError,
    PhraseError,
    PreviousPhraseError,
    QuantityError,
)
from adverbs.grammar.lexicon import Lexicon
from adverbs.language.categories import CONJ, CONTRAST, POSITIVE, REPAIR, Category, S, is_adverb
from adverbs.language.derivation import Derivation
from adverbs.language.meanings import Measure, Previous
from adverbs.language.semantics import CONTEXT, QUANTITY, MeaningError, Shift, root_shift
from adverbs.parsing.diagnostics import Diagnosis
from adverbs.parsing.driver import FAILED, RICH, drive, total, working_meaning
from adverbs.parsing.ellipsis import StepTokens, wants_after
from adverbs.parsing.pieces import PIECES
from adverbs.parsing.quantities import QuantityReader
from adverbs.parsing.reading import PhraseTypeError, Reading, Utterance, previous_reading, vector_of
from adverbs.parsing.realise import RealiseError, realise
from adverbs.parsing.table import ParseTable
from adverbs.parsing.tagging import looks_right
from adverbs.parsing.tokens import (
    COMMA,
    CONTRASTING,
    COORDINATOR,
    ENTRY,
    MAX_CHARACTERS,
    MAX_TOKENS,
    NEGATING,
    OTHER,
    REPAIRING,
    VERB,
    Token,
    Tokenizer,
    tag,
)
from adverbs.parsing.tokens import RICH as RICH_KIND

__all__ = ["Grammar", "Reading", "RealiseError", "Token", "PhraseTypeError", "Utterance"]

ADVERB_AND_POSITIVE = (Category.parse(r"(S\S)[p]"), Category.parse(r"S\S"))


class Grammar:
    """A skill's adverb grammar, ready to parse. Build it with :func:`adverbs.load_grammar`.

    Attributes
    ----------
    name : str
    axes : tuple of str
        The order of every vector.
    poles : dict
        Axis -> (positive pole word, negative pole word).
    measures : tuple
        Per axis, how its quantities are measured
        (:class:`~adverbs.language.meanings.AxisMeasure`: unit, base unit, largest quantity), or
        ``None`` for an axis that takes no quantity.
    units : UnitTable
        The units the grammar declares (:mod:`adverbs.grammar.units`).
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
        self.units = lexicon.units
        self.measures = lexicon.units.measures or (None,) * len(lexicon.axes)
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
        quantities = QuantityReader(
            lexicon.units, lambda word: [p.lower() for p in PIECES.findall(word)], self._payload
        )
        self._tokens = Tokenizer(
            lexicon,
            classes,
            lambda entries: self._payloads[entries[0].words],
            self._end,
            quantities if quantities else None,
        )
        choose = table.tagger.choose
        step = ADVERB_AND_POSITIVE if ADVERB_AND_POSITIVE in choose else ADVERB_AND_POSITIVE[1:]
        self._step = StepTokens(step, self._payload) if step in choose else None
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
        repairs = REPAIR in categories
        rich = repairs or any(isinstance(e.meaning, (Previous, Measure)) for e in entries)
        kind = RICH_KIND if rich else ENTRY
        role = (
            COMMA
            if len(words) == 1 and not words[0].isalnum() and CONJ in categories
            else COORDINATOR
            if CONJ in categories
            else CONTRASTING
            if CONTRAST in categories
            else (NEGATING if words in self._lexicon.refused else REPAIRING)
            if repairs
            else VERB
            if S in categories
            else OTHER
        )
        if len(outputs) == 1:
            return (outputs[0], values[outputs[0]], kind, entries, None, None, role)
        return (-1, None, kind, entries, choose, values, role)

    # ------------------------------------------------------------------ tokens
    def tokenize(self, text: str) -> list[Token]:
        """Typed tokens by longest match, with 1-based columns (see :mod:`adverbs.parsing.tokens`);
        when the phrase parses, each entry token's ``entry`` is the one its reading uses."""
        text = _as_text(text)
        tokens = self._tokens.tokenize(text)
        try:
            leaves = self.derive(text).leaves()
        except PhraseError:
            return tokens
        by_column = {leaf.column: leaf for leaf in leaves}
        for token in tokens:
            leaf = by_column.get(token.column)
            if leaf is not None and token.entries:
                token.entry = next(
                    (e for e in token.entries if e.category == leaf.category), token.entry
                )
        return tokens

    def _terminals(self, tokens, prefer_right=False) -> list[int]:
        """The terminal ids of entry tokens; ``prefer_right`` takes every token's right-looking
        category where it has one, or (``"degrees"``) only a degree word's (to find the best
        place to report an error)."""
        terminals = [payload[0] for payload in tag([t.payload for t in tokens], self._end)]
        if prefer_right:
            tagger = self._table.tagger
            for index, token in enumerate(tokens):
                right = [
                    c
                    for c in token.categories
                    if looks_right(c)
                    and (
                        prefer_right is True
                        or (wants_after(token) and all(c.is_functor for c in token.categories))
                    )
                ]
                if right:
                    terminals[index] = tagger.terminal_id[(right[0],)]
        return terminals

    def _outcome(self, payloads) -> tuple[bool, int]:
        """Whether entry payloads parse, or where they stop (:data:`~adverbs.parsing.driver.FAILED`
        when they parse but their meanings do not go together)."""
        ok, value = drive(self._table, tag(payloads, self._end))
        return (True, len(payloads)) if ok else (False, value)

    # ------------------------------------------------------------------ parsing
    def _shift(self, text, context) -> tuple[Shift, bool]:
        """The displacement of a phrase and whether it used the context (the hot path)."""
        tokens = self._tokens
        if (text.__class__ is str or isinstance(text, str)) and len(text) <= MAX_CHARACTERS:
            body = text.rstrip(tokens.strip)
            tagged = tokens.fast_tokens(body) if body.isascii() else None
            if tagged and len(tagged) <= MAX_TOKENS:
                ok, value = drive(self._table, tagged)
                if ok and value is not RICH:
                    shift = total(value, self._axis_count)
                    if shift is not None and any(shift.numerators):
                        return shift, False
        return self._shift_checked(_as_text(text), context)

    def _checked_tokens(self, text: str) -> list[Token]:
        tokens = self._tokens.significant_tokens(text)
        fault = self._diagnosis.lexical(text, tokens)
        if fault is not None:
            raise fault
        return tokens

    def _analysed(self, text: str, context):
        """The tokens to derive ``text`` from (the elided step put in where one is needed), and
        whether the driver's own value is the meaning (``(tokens, value)``, ``value`` ``None``
        when the meaning takes the derivation)."""
        tokens = self._checked_tokens(text)
        ok, value = drive(self._table, tag([token.payload for token in tokens], self._end))
        if ok:
            if value is RICH or any(t.payload[2] is RICH_KIND for t in tokens):
                return tokens, None
            return tokens, value
        if value == FAILED:
            return tokens, None
        elided = self._step.inserted(tokens, text) if self._step is not None else None
        if elided is not None:
            with_step, (column, words, index) = elided
            ok, value = drive(self._table, tag([token.payload for token in with_step], self._end))
            # A positive form ("far", read after "too") names no direction by itself:
            # "far more" still asks for the last step.
            directed = any(
                is_adverb(c) and c.feature != POSITIVE for token in tokens for c in token.categories
            )
            if (ok or value == FAILED) and (context is not None or not directed):
                if context is None:
                    hint = self._diagnosis.hint(tokens, index)
                    raise MissingContextError(
                        f"{words!r} has no direction to go with{hint}: said after a "
                        "correction, it compares with that one, and none was given",
                        text,
                        column,
                    )
                return with_step, None
        raise self._diagnosis.syntax(text, tokens)

    def _shift_checked(self, text: str, context) -> tuple[Shift, bool]:
        """The displacement of a phrase through typed tokens, with every check and error."""
        tokens, value = self._analysed(text, context)
        used = False
        if value is not None:
            shift = total(value, self._axis_count)
        else:
            root, used = self._derive(text, tokens, context)
            shift = root_shift(root.meaning)
        if shift is None or shift.is_zero:
            raise CancelledPhraseError(
                "the phrase asks for no change: its displacement is zero on every axis"
                if shift is not None
                else "a verb alone asks for no change",
                text,
                1,
            )
        return shift, used

    def context_of(self, text, previous=None) -> Reading | None:
        """The reading of the correction ``text`` is said after (see the module docstring)."""
        return previous_reading(self, text, previous)

    def _contextual(self, text, previous, work):
        """``work(context shift)`` for ``text`` after ``previous``; a previous correction that
        does not parse matters only to a phrase that refers to it."""
        try:
            context = self.context_of(text, previous)
        except PreviousPhraseError as error:
            try:
                return None, work(None)
            except MissingContextError:
                raise error from None
        return context, work(None if context is None else context.shift)

    def parse(self, text: str, previous=None) -> Reading:
        """The reading of ``text``, after the correction ``previous`` when one is given (a
        Reading or a phrase; see the module docstring); raises a
        :class:`~adverbs.errors.PhraseError` subclass."""
        if previous is None and text.__class__ is str:  # no context: the hot path
            return Reading(self, text, self._shift(text, None)[0])
        context, (shift, used) = self._contextual(
            text, previous, lambda shift: self._shift(text, shift)
        )
        reading = Reading(self, text, shift, context, used)
        if isinstance(text, Utterance):
            text._reading = reading  # what the phrase said after it is read against
        return reading

    def parse_all(self, text: str, previous=None) -> list[Reading]:
        """Every reading with a distinct meaning (the grammar is LALR(1), so there is one)."""
        return [self.parse(text, previous)]

    def embed(self, text: str, previous=None) -> np.ndarray:
        """The normalised vector of ``text`` (what groundings consume)."""
        if previous is None and text.__class__ is str:
            return vector_of(self._shift(text, None)[0])
        _, (shift, _) = self._contextual(text, previous, lambda s: self._shift(text, s))
        return vector_of(shift)

    def derive(self, text: str, previous=None) -> Derivation:
        """The derivation tree of ``text`` (after ``previous``, as :meth:`parse`)."""
        text_ = _as_text(text)

        def build(shift):
            tokens, _ = self._analysed(text_, shift)
            return self._derive(text_, tokens, shift)[0]

        _, root = self._contextual(text, previous, build)
        return Derivation(root, self.axes, self.poles, self.measures)

    def _derive(self, text: str, tokens, context):
        try:
            found = self._table.derive(tokens, self._terminals(tokens), text, context)
        except MeaningError as error:
            kind = {CONTEXT: MissingContextError, QUANTITY: QuantityError}.get(
                error.kind, ContradictionError
            )
            raise kind(error.message, text, error.column or 1) from None
        if found is None:
            raise self._diagnosis.syntax(text, tokens)
        return found

    def realise(self, raw) -> str:
        """A canonical phrase whose raw vector is ``raw`` (ints in -3..3 per axis, not all 0)."""
        return realise(self, raw)

    def __repr__(self) -> str:
        return f"Grammar({self.name!r}, axes={self.axes})"


def _as_text(text) -> str:
    if isinstance(text, str):
        return text
    if isinstance(text, (bytes, bytearray)):
        return bytes(text).decode("utf-8", errors="replace")
    raise PhraseTypeError(f"a phrase must be text, not {type(text).__name__}", "", 1)
