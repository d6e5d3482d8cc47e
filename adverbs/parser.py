r"""From text to readings: one regex tokenizer, an LALR(1) parser over category terminals.

The pipeline of :meth:`Grammar.parse`:

1. **Tokens.** One precompiled regular expression, built from the lexicon, splits the text into
   lexicon entries by longest match (``"a little bit"`` before ``"a little"``), ignoring case and
   spacing; every other run of letters or single sign is a token of its own, so nothing is ever
   skipped. Each token carries its entry's category as its terminal.
2. **Derivation.** The lexicon's categories are closed under forward and backward application
   and coordination, which gives a context-free grammar whose nonterminals *are* categories and
   whose rules are the combinators. lark builds its LALR(1) table with ``strict=True``, so a
   lexicon whose categories would make the grammar ambiguous is refused at load time. A small
   driver runs that table and applies each rule's semantic action on reduction: no tree is
   built on the hot path; the derivation of a reading is rebuilt on demand.
3. **Meaning.** The root's displacement, exact; normalised only there.

Plain ASCII text takes a shortcut for step 1 (lower case, split, a word trie); anything it does
not accept goes through the typed tokens, which also produce every error, so both give the same
answer. ``Grammar.parse`` parses a few tens of thousands of short phrases per second on one core.

The language of a grammar is that of its categories: a degree word ``(S\S)/(S\S)`` takes a plain
``S\S``, and coordination yields ``(S\S)[conj]``, so a degree word binds tighter than "and";
the verb ``S`` takes either (``S  S\S => S``); coordination is left-branching
(``X[conj] conj X``). These categories give every phrase one derivation, and the LALR(1) table
proves it for any lexicon a grammar file defines, or the file is refused.
"""

from __future__ import annotations

import difflib
import re
from fractions import Fraction
from math import gcd

import numpy as np
from lark import Lark
from lark.exceptions import GrammarError
from lark.lexer import Lexer

from adverbs.categories import BACKWARD, CONJ, CONJ_FEATURE, Atom, Category, Functor, backward, forward
from adverbs.derivation import Derivation, Leaf, Step, describe_meaning
from adverbs.errors import (
    AdverbError, CancelledPhraseError, PhraseError, EmptyPhraseError, ForeignWordError, GrammarFileError,
    IncompletePhraseError, PhraseTooLongError, UnexpectedWordError, UnknownWordError,
    WrongSkillError,
)
from adverbs.lexicon import Entry, Lexicon
from adverbs.semantics import SCALE_OF_MAXIMUM, Scale, Shift, coordination, normalize

PIECES = re.compile(r"\w+|[^\w\s]")
MAX_CHARACTERS = 10_000
MAX_TOKENS = 200
END = "$END"

# Rule kinds. Backward application is split by what the functor is: an adverb applied to a skill
# (``S  S\S``) or a post-modifying degree word applied to an adverb (``S\S  (S\S)\(S\S)``).
_RULE_UNIT, _RULE_FORWARD, _RULE_BACKWARD, _RULE_COORDINATE, _RULE_TO_SKILL = 0, 1, 2, 3, 4
_SYMBOLS = {_RULE_FORWARD: ">", _RULE_BACKWARD: "<", _RULE_COORDINATE: "<Φ>", _RULE_TO_SKILL: "<"}


class Token:
    """A typed token: its text as typed, 1-based column, terminal and lexicon entry."""

    __slots__ = ("text", "column", "terminal", "entry", "kind", "detail")

    def __init__(self, text, column, terminal, entry, kind, detail=None):
        self.text, self.column, self.terminal, self.entry, self.kind = text, column, terminal, entry, kind
        self.detail = detail

    @property
    def category(self) -> Category | None:
        return None if self.entry is None else self.entry.category

    def __repr__(self) -> str:
        return f"Token({self.text!r}, column={self.column}, category={self.category}, kind={self.kind!r})"


def _symbol_name(category: Category) -> str:
    """A lark-safe rule name for a category: ``(S\\S)/(S\\S)`` -> ``c_l_s_b_s_r_f_l_s_b_s_r``."""
    text = str(category)
    out = []
    for char in text:
        out.append({"(": "l_", ")": "_r", "/": "_f_", "\\": "_b_", "[": "_x_", "]": ""}.get(char, char.lower()))
    return "c_" + "".join(out)


def closure(categories, coordinable) -> set[Category]:
    """Every category derivable from ``categories`` by application and coordination."""
    found = set(categories)
    while True:
        new = set()
        for left in found:
            for right in found:
                for result in (forward(left, right), backward(left, right)):
                    if result is not None and result not in found:
                        new.add(result)
        for category in coordinable:
            if category in found and category.with_feature(CONJ_FEATURE) not in found:
                new.add(category.with_feature(CONJ_FEATURE))
        if not new:
            return found
        found |= new


class _TokenFeeder(Lexer):
    """lark wants a lexer to build its table; tokens come from the grammar's trie instead."""

    def __init__(self, conf):
        pass

    def lex(self, data):
        yield from data


class Reading:
    """One reading of a phrase: exact raw vector, normalised vector, meaning, derivation."""

    __slots__ = ("grammar", "phrase", "shift", "_raw", "_derivation")

    def __init__(self, grammar: "Grammar", phrase: str, shift: Shift):
        self.grammar = grammar
        self.phrase = phrase
        self.shift = shift
        self._raw = None
        self._derivation = None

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
    return np.array([-1.0 if n <= -scale else 1.0 if n >= scale else n / scale for n in shift.numerators],
                    dtype=np.float64)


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
        self.coordinable = lexicon.coordinable
        self.sources = lexicon.sources
        self.trailing = lexicon.trailing
        self._build_table()
        self.start_categories = tuple(self._roots)
        self._build_tokenizer()

    # ------------------------------------------------------------------ building
    def _build_table(self) -> None:
        lexicon = self._lexicon
        lexical = {entry.category for entry in lexicon.entries}
        adverb_like = lexical - {CONJ}
        categories = closure(adverb_like, lexicon.coordinable)
        roots = [c for c in lexicon.start if c in categories]
        roots += [c.with_feature(CONJ_FEATURE) for c in lexicon.start
                  if c in lexicon.coordinable and c.with_feature(CONJ_FEATURE) in categories]
        if not roots:
            raise GrammarFileError("no start category can be built from this lexicon",
                                   lexicon.sources[-1] if lexicon.sources else "")
        self._roots = roots
        self.terminal_of: dict[Category, str] = {}
        for index, category in enumerate(sorted(lexical, key=str)):
            self.terminal_of[category] = "CONJ" if category == CONJ else f"T{index}"
        self.category_of_terminal = {t: c for c, t in self.terminal_of.items()}

        names = {category: _symbol_name(category) for category in categories}
        self._category_of_symbol = {name: category for category, name in names.items()}
        rules: list[str] = ["start: " + " | ".join(names[c] for c in roots)]
        self._rule_kinds: dict[tuple[str, tuple[str, ...]], int] = {}
        productions: dict[str, list[tuple[str, ...]]] = {}

        def add(result, expansion, kind):
            productions.setdefault(names[result], []).append(expansion)
            self._rule_kinds[(names[result], expansion)] = kind

        for category in sorted(categories, key=str):
            if category in lexical:
                add(category, (self.terminal_of[category],), _RULE_UNIT)
        for left in sorted(categories, key=str):
            for right in sorted(categories, key=str):
                result = forward(left, right)
                if result is not None:
                    add(result, (names[left], names[right]), _RULE_FORWARD)
                result = backward(left, right)
                if result is not None:
                    kind = _RULE_TO_SKILL if isinstance(left, Atom) else _RULE_BACKWARD
                    add(result, (names[left], names[right]), kind)
        if CONJ in lexical:
            for category in lexicon.coordinable:
                if category in categories:
                    joined = category.with_feature(CONJ_FEATURE)
                    add(joined, (names[category], "CONJ", names[category]), _RULE_COORDINATE)
                    add(joined, (names[joined], "CONJ", names[category]), _RULE_COORDINATE)
        for name, expansions in productions.items():
            rules.append(f"{name}: " + " | ".join(" ".join(e) for e in expansions))
        rules.append("%declare " + " ".join(sorted(self.category_of_terminal)))
        self.cfg_text = "\n".join(rules) + "\n"
        try:
            lark = Lark(self.cfg_text, parser="lalr", lexer=_TokenFeeder, strict=True, keep_all_tokens=True)
        except GrammarError as error:
            raise self._ambiguity_error(str(error)) from None
        table = lark.parser.parser.parser.parse_table
        self._start_state = table.start_states["start"]
        self._end_state = table.end_states["start"]
        self._rules = []
        rule_index: dict[object, int] = {}
        actions: dict[int, dict[str, int]] = {}
        for state, moves in table.states.items():
            row = {}
            for symbol, (action, argument) in moves.items():
                symbol = str(symbol)
                if action.name == "Shift":
                    row[symbol] = argument
                else:
                    if argument not in rule_index:
                        expansion = tuple(str(s.name) for s in argument.expansion)
                        origin = str(argument.origin.name)
                        kind = self._rule_kinds.get((origin, expansion), _RULE_UNIT)
                        rule_index[argument] = len(self._rules)
                        self._rules.append((origin, len(expansion), kind, expansion))
                    row[symbol] = ~rule_index[argument]
            actions[state] = row
        self._actions = [actions[state] for state in range(len(actions))]
        self._rule_origins = [rule[0] for rule in self._rules]
        self._rule_sizes = [rule[1] for rule in self._rules]
        self._rule_kinds_by_index = [rule[2] for rule in self._rules]
        self._axis_count = len(lexicon.axes)
        self._fold_unit_reductions()
        self._index_table()

    def _index_table(self) -> None:
        """The table as lists indexed by small integers, for :meth:`_drive`."""
        names = sorted(self.category_of_terminal) + [END]
        self._terminal_id = {name: index for index, name in enumerate(names)}
        origins = sorted(set(self._rule_origins))
        origin_id = {name: index for index, name in enumerate(origins)}
        self._rule_origin_ids = [origin_id[name] for name in self._rule_origins]
        self._start_origin = origin_id["start"]
        self._action_rows = [[row.get(name) for name in names] for row in self._actions]
        self._goto_rows = [[row.get(name, -1) for name in origins] for row in self._actions]

    def _fold_unit_reductions(self) -> None:
        """Shift a token and reduce it to its category in one move.

        A state reached by shifting a terminal whose only action, whatever comes next, is the
        unit rule ``category: TERMINAL`` is skipped: the shift goes straight to the state the
        reduction would reach. The language and the derivations are unchanged.
        """
        for row in self._actions:
            for symbol, target in list(row.items()):
                if symbol not in self.category_of_terminal or target < 0:
                    continue
                moves = set(self._actions[target].values())
                if len(moves) != 1:
                    continue
                (move,) = moves
                if move >= 0:
                    continue
                origin, size, kind, _ = self._rules[move ^ -1]
                if size == 1 and kind == _RULE_UNIT and origin != "start" and origin in row:
                    row[symbol] = row[origin]

    def _ambiguity_error(self, message: str) -> GrammarFileError:
        involved = set()
        for name, category in self._category_of_symbol.items():
            if re.search(rf"(?<![\w]){re.escape(name)}(?![\w])", message):
                involved.add(category)
        for terminal, category in self.category_of_terminal.items():
            if re.search(rf"(?<![\w]){re.escape(terminal)}(?![\w])", message):
                involved.add(category)
        entries = [entry for entry in self._lexicon.entries if entry.category in involved]
        by_category: dict[str, list[Entry]] = {}
        for entry in entries:
            by_category.setdefault(str(entry.category), []).append(entry)
        named = "; ".join(
            f"{category}: " + ", ".join(f"{e.text!r} ({e.source[0]}:{e.source[1]})" for e in group[:2])
            + (f" and {len(group) - 2} more" if len(group) > 2 else "")
            for category, group in sorted(by_category.items()))
        path, line = entries[-1].source if entries else (self._lexicon.sources[-1], 0)
        return GrammarFileError(
            "the lexicon makes the grammar ambiguous: a phrase could be derived in two ways "
            f"(an LALR(1) conflict among {', '.join(sorted(by_category)) or 'its categories'}); "
            f"entries involved: {named or '(none)'}",
            path, line, entries[-1].column if entries else 0,
        )

    def _build_tokenizer(self) -> None:
        """A trie from lower-case pieces to entries (and to other skills' words and refused words).

        Text is cut into pieces by one regular expression, runs of word characters or single
        other signs (:data:`PIECES`), so nothing is ever skipped; the longest sequence of
        pieces that spells an entry becomes a token.
        """
        lexicon = self._lexicon
        self._trie: dict = {}
        self._working: dict[tuple[str, ...], object] = {}

        def insert(words, payload):
            pieces = [piece.lower() for word in words for piece in PIECES.findall(word)]
            node = self._trie
            for piece in pieces[:-1]:
                node = node.setdefault(piece, [None, {}])[1]
            last = node.setdefault(pieces[-1], [None, {}])
            if last[0] is None:
                last[0] = payload

        for entry in lexicon.entries:
            working = self._working_meaning(entry)
            self._working[entry.words] = working
            terminal = self.terminal_of[entry.category]
            insert(entry.words, (self._terminal_id[terminal], working, "entry", entry, terminal))
        for words, info in lexicon.foreign.items():
            insert(words, (None, None, "foreign", info, None))
        for words, reason in lexicon.refused.items():
            insert(words, (None, None, "refused", reason, None))
        self._trailing_marks = {mark for mark in self.trailing if len(mark) == 1}
        self._strip = "".join(sorted(self._trailing_marks)) + " \t\n\r\x0b\x0c"
        words = {word for entry in lexicon.entries for word in entry.words}
        # The fast path cuts words at spaces and commas only; that is the same cut as PIECES
        # when every entry's words are runs of letters and digits or a lone comma.
        self._fast = all(word == "," or word.isalnum() for word in words)
        self._entry_words = {word for entry in lexicon.entries for word in entry.words}
        self._vocabulary = sorted({entry.text for entry in lexicon.entries if entry.text.isascii()}
                                  | {word for entry in lexicon.entries for word in entry.words if word.isalpha()})
        self._examples: dict[str, list[str]] = {}
        for entry in lexicon.entries:
            self._examples.setdefault(self.terminal_of[entry.category], []).append(entry.text)

    def _fast_tokens(self, text: str):
        """Terminal ids and working meanings of plain ASCII text without trailing punctuation,
        by longest match, or ``None`` to take the checked path."""
        words = text.lower().replace(",", " , ").split()
        terminals, meanings = [], []
        trie = self._trie
        position, count = 0, len(words)
        while position < count:
            node = trie.get(words[position])
            if node is None:
                return None
            found, found_end = node[0], position + 1
            children, end = node[1], position + 1
            while end < count and children:
                node = children.get(words[end])
                if node is None:
                    break
                end += 1
                if node[0] is not None:
                    found, found_end = node[0], end
                children = node[1]
            if found is None or found[2] != "entry":
                return None
            terminals.append(found[0])
            meanings.append(found[1])
            position = found_end
        return terminals, meanings

    # ------------------------------------------------------------------ tokens
    def tokenize(self, text: str) -> list[Token]:
        """Typed tokens by longest match, with 1-based columns.

        Each token's ``kind`` is that of its entry (adverb, degree, verb, conj), or ``foreign``
        (a word of another skill), ``refused``, ``trailing`` (a punctuation mark that may end
        the phrase) or ``unknown``.
        """
        text = _as_text(text)
        pieces = [(match.group(), match.start(), match.end()) for match in PIECES.finditer(text)]
        lowered = [piece.lower() for piece, _, _ in pieces]
        tokens = []
        position, count = 0, len(pieces)
        while position < count:
            node = self._trie.get(lowered[position])
            found, found_end = (node[0], position + 1) if node is not None else (None, position + 1)
            end = position + 1
            children = node[1] if node is not None else {}
            while end < count and children:
                node = children.get(lowered[end])
                if node is None:
                    break
                end += 1
                if node[0] is not None:
                    found, found_end = node[0], end
                children = node[1]
            start_offset, stop_offset = pieces[position][1], pieces[found_end - 1][2]
            piece_text = text[start_offset:stop_offset]
            if found is None:
                kind = "trailing" if lowered[position] in self._trailing_marks else "unknown"
                tokens.append(Token(piece_text, start_offset + 1, None, None, kind))
            elif found[2] == "entry":
                tokens.append(Token(piece_text, start_offset + 1, found[4], found[3], found[3].kind))
            else:
                tokens.append(Token(piece_text, start_offset + 1, None, None, found[2], found[3]))
            position = found_end
        return tokens

    def _tokens_or_error(self, text: str) -> list[Token]:
        """The tokens to parse (trailing punctuation dropped), or the first lexical fault raised."""
        if len(text) > MAX_CHARACTERS:
            raise PhraseTooLongError(f"the phrase is longer than {MAX_CHARACTERS} characters", text,
                                     MAX_CHARACTERS + 1)
        tokens = self.tokenize(text)
        end = len(tokens)
        while end and tokens[end - 1].kind == "trailing":
            end -= 1
        if end == 0:
            raise EmptyPhraseError("the phrase is empty", text, 1)
        for index, token in enumerate(tokens[:end]):
            if token.kind == "unknown":
                raise self._unknown(text, tokens, index, end)
            if token.kind == "refused":
                reason = token.detail
                raise UnknownWordError(f"{token.text!r} is not part of this language: {reason}", text, token.column)
            if token.kind == "trailing":
                raise UnexpectedWordError(f"{token.text!r} may only end the phrase", text, token.column,
                                          ("an adverb or a coordinator",))
            if token.kind == "foreign":
                kind, skill = token.detail
                if kind == "verb":
                    raise WrongSkillError(f"{token.text!r} is a verb of the skill {skill}, not of {self.name}"
                                          f" (verbs here: {', '.join(self.verbs) or 'none'})", text, token.column)
                raise ForeignWordError(f"{token.text!r} belongs to no axis of {self.name} (axes here: "
                                       f"{', '.join(self.axes)})", text, token.column)
        if end > MAX_TOKENS:
            raise PhraseTooLongError(f"the phrase has more than {MAX_TOKENS} words", text, tokens[MAX_TOKENS].column)
        return tokens[:end]

    def _unknown(self, text: str, tokens: list[Token], index: int, end: int) -> UnknownWordError:
        """The error for the unknown token at ``index``.

        A run of unknown tokens made of words that do occur inside multiword entries ("to the
        lfet") is blamed on its first word that occurs in none ("lfet"); a run made only of such
        words ("to the") is an incomplete entry.
        """
        run = index
        while run < end and tokens[run].kind == "unknown" and tokens[run].text.lower() in self._entry_words:
            run += 1
        if run < end and tokens[run].kind == "unknown":
            token = tokens[run]
            word = token.text.lower()
            suggestions = difflib.get_close_matches(word, self._vocabulary, n=3, cutoff=0.6)
            message = f"unknown word {token.text!r}"
        else:
            token = tokens[index]
            word = token.text.lower()
            suggestions = [entry.text for entry in self.lexicon if word in entry.words][:3]
            message = f"{token.text!r} is only part of an entry"
        if suggestions:
            message += "; did you mean " + " or ".join(repr(s) for s in suggestions) + "?"
        return UnknownWordError(message, text, token.column, suggestions)

    # ------------------------------------------------------------------ parsing
    @staticmethod
    def _working_meaning(entry: Entry):
        """The form an entry's meaning takes inside :meth:`_drive`.

        Every adverb constituent the categories allow is a scaled lexical adverb, and every
        coordination (or skill) a sum of such terms, so the driver carries a *term*
        ``(numerator, denominator, ((axis, amount), ...))`` for an adverb, ``(numerator,
        denominator)`` for a degree word, a list of terms for a coordination or a modified skill,
        and ``None`` for a bare verb or a coordinator. The sum is formed once, at the root
        (:meth:`_total`). This is the same arithmetic as :mod:`adverbs.semantics`, done with
        small integers; tests compare the two on every reading.
        """
        meaning = entry.meaning
        if isinstance(meaning, Shift):
            return (1, meaning.denominator, tuple((i, n) for i, n in enumerate(meaning.numerators) if n))
        if isinstance(meaning, Scale):
            return (meaning.numerator, meaning.denominator)
        return None

    def _total(self, value) -> Shift | None:
        """The displacement of a driver value: a term, a list of terms, or ``None``."""
        if value is None:
            return None
        terms = (value,) if value.__class__ is tuple else value
        denominator = 1
        for _, den, _ in terms:
            if denominator % den:
                denominator = denominator * den // gcd(denominator, den)
        numerators = [0] * self._axis_count
        for num, den, amounts in terms:
            factor = num * (denominator // den)
            for axis, amount in amounts:
                numerators[axis] += factor * amount
        common = gcd(denominator, *numerators)
        if common > 1:
            return Shift(tuple(n // common for n in numerators), denominator // common)
        return Shift(tuple(numerators), denominator)

    def _drive(self, terminals, meanings):
        """Run the LALR table over terminal ids; ``(True, value)`` or ``(False, (position, states))``."""
        action_rows, goto_rows = self._action_rows, self._goto_rows
        origins, sizes, kinds = self._rule_origin_ids, self._rule_sizes, self._rule_kinds_by_index
        start_origin = self._start_origin
        state = self._start_state
        states = [state]
        values = []
        count = len(terminals)
        end = self._terminal_id[END]
        position = 0
        terminal = terminals[0] if count else end
        while True:
            action = action_rows[state][terminal]
            if action is None:
                return False, (position, states)
            if action >= 0:
                states.append(action)
                state = action
                values.append(meanings[position])
                position += 1
                terminal = terminals[position] if position < count else end
                continue
            rule = ~action
            kind = kinds[rule]
            if kind == _RULE_FORWARD:
                num, den, amounts = values.pop()
                scale = values[-1]
                values[-1] = (scale[0] * num, scale[1] * den, amounts)
            elif kind == _RULE_COORDINATE:
                right = values.pop()
                values.pop()
                left = values[-1]
                if left.__class__ is list:
                    left.append(right)
                else:
                    values[-1] = [left, right]
            elif kind == _RULE_TO_SKILL:
                adverb = values.pop()
                skill = values[-1]
                if skill is None:
                    values[-1] = skill = []
                if adverb.__class__ is list:
                    skill.extend(adverb)
                else:
                    skill.append(adverb)
            elif kind == _RULE_BACKWARD:
                scale = values.pop()
                num, den, amounts = values[-1]
                values[-1] = (scale[0] * num, scale[1] * den, amounts)
            size = sizes[rule]
            if size > 1:
                del states[1 - size:]
            origin = origins[rule]
            if origin == start_origin:
                return True, values[-1]
            state = goto_rows[states[-2]][origin]
            states[-1] = state

    def _acceptable(self, states) -> list[str]:
        """Terminals the parser could take next from this stack (after its reductions)."""
        accepted = []
        for terminal in list(self.category_of_terminal) + [END]:
            stack = list(states)
            while True:
                action = self._actions[stack[-1]].get(terminal)
                if action is None:
                    break
                if action >= 0:
                    accepted.append(terminal)
                    break
                origin, size, _, _ = self._rules[~action]
                del stack[len(stack) - size:]
                if origin == "start":
                    accepted.append(terminal)
                    break
                stack.append(self._actions[stack[-1]][origin])
        return accepted

    def _describe_terminals(self, terminals) -> list[str]:
        described = []
        for terminal in terminals:
            if terminal == END:
                described.append("the end of the phrase")
                continue
            category = self.category_of_terminal[terminal]
            words = self._examples.get(terminal, [])
            shown = ", ".join(repr(w) for w in words[:5]) + (", ..." if len(words) > 5 else "")
            described.append(f"{_kind_name(category)} such as {shown}" if shown else str(category))
        return described

    def _syntax_error(self, text: str, tokens: list[Token], position: int, states) -> AdverbError:
        expected = self._describe_terminals(self._acceptable(states))
        if position >= len(tokens):
            last = tokens[-1]
            column = last.column + len(last.text)
            return IncompletePhraseError(
                f"the phrase stops after {last.text!r}; expected " + " or ".join(expected), text,
                min(column, max(len(text), 1)), expected)
        token = tokens[position]
        return UnexpectedWordError(f"{token.text!r} cannot come here; expected " + " or ".join(expected)
                                   if expected else f"{token.text!r} cannot come here", text, token.column, expected)

    def _shift(self, text) -> Shift:
        """The displacement of a phrase, or the phrase's error raised (the hot path)."""
        if text.__class__ is str and self._fast and len(text) <= MAX_CHARACTERS:
            body = text.rstrip(self._strip)
            tokens = self._fast_tokens(body) if body.isascii() else None
            if tokens is not None and tokens[0] and len(tokens[0]) <= MAX_TOKENS:
                ok, value = self._drive(*tokens)
                if ok:
                    shift = self._total(value)
                    if shift is not None and any(shift.numerators):
                        return shift
        return self._shift_checked(_as_text(text))

    def _shift_checked(self, text: str) -> Shift:
        """The displacement of a phrase through typed tokens, with every check and error."""
        tokens = self._tokens_or_error(text)
        meanings = [self._working[t.entry.words] for t in tokens]
        ok, value = self._drive([self._terminal_id[t.terminal] for t in tokens], meanings)
        if not ok:
            raise self._syntax_error(text, tokens, *value)
        shift = self._total(value)
        if shift is None or shift.is_zero:
            raise CancelledPhraseError(
                "the phrase asks for no change: its displacement is zero on every axis"
                if shift is not None else "a verb alone asks for no change", text, 1)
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
        tokens = self._tokens_or_error(_as_text(text))
        leaves = [Leaf(t.text, t.column, t.entry.category, t.entry.meaning) for t in tokens]
        ok, result = self._drive_tree([t.terminal for t in tokens], leaves)
        if not ok:
            raise self._syntax_error(text, tokens, *result)
        return Derivation(result, self.axes, self.poles)

    def _drive_tree(self, terminals, leaves):
        actions, rules = self._actions, self._rules
        states, values = [self._start_state], []
        position, count = 0, len(terminals)
        terminal = terminals[0] if count else END
        while True:
            action = actions[states[-1]].get(terminal)
            if action is None:
                return False, (position, states)
            if action >= 0:
                states.append(action)
                values.append(leaves[position])
                position += 1
                terminal = terminals[position] if position < count else END
                continue
            origin, size, kind, _ = rules[~action]
            if kind != _RULE_UNIT:
                children = tuple(values[len(values) - size:])
                del values[len(values) - size:]
                category = self._category_of_symbol[origin]
                if kind == _RULE_FORWARD:
                    meaning = children[0].meaning.apply(children[1].meaning)
                elif kind in (_RULE_BACKWARD, _RULE_TO_SKILL):
                    meaning = children[1].meaning.apply(children[0].meaning)
                else:
                    meaning = coordination(children[0].meaning, children[2].meaning)
                values.append(Step(_SYMBOLS[kind], category, meaning, children))
            del states[len(states) - size:]
            if origin == "start":
                return True, values[-1]
            states.append(actions[states[-1]][origin])

    # ------------------------------------------------------------------ realising
    def realise(self, raw) -> str:
        """A canonical phrase whose raw vector is ``raw`` (ints in -3..3 per axis, not all 0)."""
        values = list(raw)
        if len(values) != len(self.axes):
            raise RealiseError(f"expected {len(self.axes)} values (axes {', '.join(self.axes)}), got {len(values)}")
        if any(isinstance(v, bool) or int(v) != v or not -3 <= v <= 3 for v in values) or not any(values):
            raise RealiseError(f"each value must be an integer in -3..3 and not all zero, got {values}")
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
            if entry.kind == "degree" and entry.meaning.value == value:
                return entry.text
        raise RealiseError(f"the grammar has no degree word of scale {value}")

    def __repr__(self) -> str:
        return f"Grammar({self.name!r}, axes={self.axes})"


class RealiseError(AdverbError, ValueError):
    """A raw vector that no canonical phrase realises."""


def _kind_name(category: Category) -> str:
    if category == CONJ:
        return "a coordinator"
    if isinstance(category, Functor) and category.slash == BACKWARD and category.result == category.argument:
        return "an adverb"
    if isinstance(category, Functor):
        return "a degree word"
    return "a verb"


def _as_text(text) -> str:
    if isinstance(text, str):
        return text
    if isinstance(text, (bytes, bytearray)):
        return bytes(text).decode("utf-8", errors="replace")
    raise PhraseTypeError(f"a phrase must be text, not {type(text).__name__}", "", 1)


class PhraseTypeError(PhraseError):
    """A phrase that is not text at all."""
