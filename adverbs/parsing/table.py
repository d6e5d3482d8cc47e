r"""From a lexicon to an LALR(1) table whose nonterminals are categories.

The lexicon's categories are closed under the combinators of :mod:`adverbs.language.combinators`,
which gives a context-free grammar: one nonterminal per category, one production per way a
combinator builds a category from others. lark builds its LALR(1) table with ``strict=True``, so a
lexicon whose categories would let a phrase be derived in two ways is refused at load time, with the
entries named.

**Words with several categories.** The entries of one word list form a *class* ("further": a
degree word and, on Fetch Slide, an adverb). A token's terminal is a set of categories chosen
from its class by the word after it (:mod:`adverbs.parsing.tagging`), and each category of that set
has a unit production from the terminal, so LALR(1) settles the rest from the left context
("left" after "too" is a positive form, elsewhere an adverb). The tagger is a function and the
table has no conflict, so every phrase still has one derivation, proved when the grammar loads.

The hot loop (:mod:`adverbs.parsing.driver`) runs that table on integer ids. Derivation trees and
the words expected after an error come from lark itself: ``Lark.parse`` with a transformer, and
``UnexpectedToken.accepts``."""

from __future__ import annotations

import re
from dataclasses import dataclass
from itertools import product

from lark import Lark
from lark import Token as LarkToken
from lark.exceptions import GrammarError, UnexpectedInput, UnexpectedToken
from lark.grammar import Rule
from lark.lexer import Lexer

from adverbs.errors import GrammarFileError
from adverbs.grammar.lexicon import is_scale_category
from adverbs.language.categories import DESCRIBED_SKILL, NEGATED, ROOT, Atom, Category, S, is_adverb
from adverbs.language.combinators import (
    BACKWARD,
    COMBINATORS,
    CONTRAST,
    COORDINATION,
    FORWARD,
    FRAMING,
    NEGATED_CONTRAST,
    NEGATION,
    REPAIRING,
    Combinator,
)
from adverbs.parsing import driver
from adverbs.parsing.derivations import DerivationBuilder
from adverbs.parsing.tagging import Tagger

END = "$END"
MAX_CATEGORIES = 64
"""Categories a lexicon, closed under the combinators, may have at most."""


def combinations(categories, coordinable):
    """Every ``(combinator, children, result)`` the combinators make of ``categories``.

    The middle child of a three-child rule is a word such as a coordinator, an atom, so only
    atoms are tried there.
    """
    categories = list(categories)
    atoms = [c for c in categories if isinstance(c, Atom)]
    for combinator in COMBINATORS:
        pools = [categories] * combinator.arity
        if combinator.arity == 3:
            pools[1] = atoms
        for children in product(*pools):
            result = combinator.categories(children, coordinable)
            if result is not None:
                yield combinator, children, result


def closure(categories, coordinable, entries=()) -> set[Category]:
    """Every category derivable from ``categories`` by the combinators; more than
    :data:`MAX_CATEGORIES` are refused at the entry that brings in one too many."""
    found = set(categories)
    seen: list = []
    for entry in entries:
        if entry.category not in seen:
            seen.append(entry.category)
            if len(seen) > MAX_CATEGORIES:
                raise GrammarFileError(
                    f"the lexicon has more than {MAX_CATEGORIES} categories; simplify them",
                    entry.source[0],
                    entry.source[1],
                    entry.column,
                )
    while True:
        new = {result for _, _, result in combinations(sorted(found, key=str), coordinable)} - found
        if not new:
            return found
        found |= new
        if len(found) > MAX_CATEGORIES:
            last = entries[-1] if entries else None
            raise GrammarFileError(
                f"the lexicon's categories combine into more than {MAX_CATEGORIES} "
                "categories; simplify them",
                *((last.source[0], last.source[1], last.column) if last else ("",)),
            )


def symbol_name(category: Category) -> str:
    """A lark-safe rule name for a category: ``(S\\S)/(S\\S)`` -> ``c_l_s_b_s_r_f_l_s_b_s_r``."""
    marks = {"(": "l_", ")": "_r", "/": "_f_", "\\": "_b_", "[": "_x_", "]": ""}
    return "c_" + "".join(marks.get(char, char.lower()) for char in str(category))


@dataclass(frozen=True)
class Production:
    """``category -> children`` by ``combinator``; ``None`` for a unit production from a
    terminal, whose ``choice`` is the index of ``category`` in the terminal's category set."""

    category: Category
    children: tuple[str, ...]
    combinator: Combinator | None
    choice: int = 0


class _TokenFeeder(Lexer):
    """lark wants a lexer; the tokens are made by :mod:`adverbs.parsing.tokens` and handed over as
    a list.
    """

    def __init__(self, conf):
        pass

    def lex(self, lexer_state, parser_state=None):
        # lark hands a custom lexer the parser's input: here, the list of tokens.
        yield from lexer_state


def _driver_op(production: Production, children: tuple) -> int:
    """What the driver does on reducing ``production`` (see :mod:`adverbs.parsing.driver`)."""
    combinator = production.combinator
    if combinator is FORWARD:
        if not is_scale_category(children[0]):
            return driver.OP_SECOND
        return driver.OP_SCALE_SCALE if is_scale_category(children[1]) else driver.OP_SCALE_RIGHT
    if combinator is BACKWARD:
        if children[0] == S:
            return driver.OP_ADD_TO_SKILL
        if children[0].feature == NEGATED:
            return driver.OP_RICH_FIRST
        return (
            driver.OP_SCALE_SCALE_LEFT if is_scale_category(children[0]) else driver.OP_SCALE_LEFT
        )
    if combinator is COORDINATION:
        return driver.OP_RESTATE if production.category.feature == "dmix" else driver.OP_SUM
    if combinator is CONTRAST:
        return driver.OP_CONTRAST
    if combinator is FRAMING:
        return driver.OP_SECOND
    if combinator in (REPAIRING, NEGATED_CONTRAST):
        return driver.OP_RICH_FIRST
    if combinator is NEGATION:
        return driver.OP_RICH_LAST
    raise ValueError(f"no driver operation for {combinator}")


class ParseTable:
    """The category grammar of a lexicon, its lark parser and the driver's integer table."""

    def __init__(self, lexicon):
        self.lexicon = lexicon
        source = lexicon.sources[-1] if lexicon.sources else ""
        lexical = {entry.category for entry in lexicon.entries}
        categories = closure(lexical, lexicon.coordinable, lexicon.entries)
        self.roots = tuple(
            sorted(
                (
                    c
                    for c in categories
                    if c.plain in lexicon.start
                    and (c == DESCRIBED_SKILL or (c.feature in ROOT and (c == S or is_adverb(c))))
                ),
                key=str,
            )
        )
        if not self.roots:
            raise GrammarFileError("no start category can be built from this lexicon", source)
        self.names = {category: symbol_name(category) for category in categories}
        self.category_of_symbol = {name: category for category, name in self.names.items()}
        combined = list(combinations(sorted(categories, key=str), lexicon.coordinable))
        self.tagger = Tagger(lexicon, combined)
        self.terminal_sets = self.tagger.terminal_sets
        self.terminal_names = [f"T{index}" for index in range(len(self.terminal_sets))]
        self.productions = [
            Production(category, (self.terminal_names[index],), None, choice)
            for index, categories_ in enumerate(self.terminal_sets)
            for choice, category in enumerate(categories_)
        ]
        self.productions += [
            Production(result, tuple(self.names[c] for c in children), combinator)
            for combinator, children, result in combined
        ]
        self.cfg_text = self._cfg_text()
        try:
            self.lark = Lark(
                self.cfg_text, parser="lalr", lexer=_TokenFeeder, strict=True, keep_all_tokens=True
            )
        except GrammarError as error:
            raise self._ambiguity_error(str(error)) from None
        self._index()

    def _cfg_text(self) -> str:
        by_origin: dict[str, list[str]] = {}
        for index, production in enumerate(self.productions):
            by_origin.setdefault(self.names[production.category], []).append(
                f"{' '.join(production.children)} -> p{index}"
            )
        lines = ["start: " + " | ".join(self.names[c] for c in self.roots)]
        lines += [
            f"{name}: " + " | ".join(alternatives) for name, alternatives in by_origin.items()
        ]
        lines.append("%declare " + " ".join(self.terminal_names))
        return "\n".join(lines) + "\n"

    # ------------------------------------------------------------------ the driver's table
    def _index(self) -> None:
        """The table as lists indexed by small integers, for :func:`adverbs.parsing.driver.drive`.

        lark's interactive parser reads its rows from ``parser_state.parse_conf.parse_table``
        (``InteractiveParser.choices()`` is one row of it); the driver takes the same table,
        once, through that path, which holds no private name.
        """
        table = self.lark.parse_interactive([]).parser_state.parse_conf.parse_table
        terminals = self.terminal_names + [END]
        self.terminal_id = {name: index for index, name in enumerate(terminals)}
        self.end_terminal = self.terminal_id[END]
        rules: list[Rule] = []
        rule_index: dict[Rule, int] = {}
        by_state: dict[int, dict[str, int]] = {}
        for state, moves in table.states.items():
            row = {}
            for symbol, (action, argument) in moves.items():
                if action.name == "Shift":
                    row[str(symbol)] = argument
                    continue
                if argument not in rule_index:
                    rule_index[argument] = len(rules)
                    rules.append(argument)
                row[str(symbol)] = ~rule_index[argument]
            by_state[state] = row
        rows = [by_state[state] for state in range(len(by_state))]
        origins = sorted({str(rule.origin.name) for rule in rules})
        origin_id = {name: index for index, name in enumerate(origins)}
        self.start_state = table.start_states["start"]
        self.start_origin = origin_id["start"]
        self.rule_origins = [origin_id[str(rule.origin.name)] for rule in rules]
        self.rule_sizes = [len(rule.expansion) for rule in rules]
        self.rule_ops = []
        for rule in rules:
            if rule.alias is None:
                self.rule_ops.append(driver.OP_KEEP)
                continue
            production = self.productions[int(rule.alias[1:])]
            if production.combinator is None:
                single = (
                    len(self.terminal_sets[self.terminal_names.index(production.children[0])]) == 1
                )
                self.rule_ops.append(
                    driver.OP_KEEP if single else driver.OP_SELECT + production.choice
                )
                continue
            children = tuple(self.category_of_symbol.get(name) for name in production.children)
            self.rule_ops.append(_driver_op(production, children))
        self._fold_unit_reductions(rows, rules)
        self.action_rows = [[row.get(name) for name in terminals] for row in rows]
        self.goto_rows = [[row.get(name, -1) for name in origins] for row in rows]

    def _fold_unit_reductions(self, rows, rules) -> None:
        """Shift a token and reduce it to its category in one move.

        A state reached by shifting a terminal whose only action, whatever comes next, is the
        unit rule ``category: TERMINAL`` (one that keeps the token's value) is skipped: the
        shift goes straight to the state the reduction would reach. The language and the
        derivations are unchanged.
        """
        terminals = set(self.terminal_names)
        for row in rows:
            for symbol, target in list(row.items()):
                if symbol not in terminals or target < 0:
                    continue
                moves = set(rows[target].values())
                if len(moves) != 1:
                    continue
                (move,) = moves
                if move >= 0:
                    continue
                rule = rules[~move]
                origin = str(rule.origin.name)
                if (
                    len(rule.expansion) == 1
                    and self.rule_ops[~move] == driver.OP_KEEP
                    and origin != "start"
                    and origin in row
                ):
                    row[symbol] = row[origin]

    # ------------------------------------------------------------------ through lark's API
    def _lark_tokens(self, terminals) -> list[LarkToken]:
        return [
            LarkToken(self.terminal_names[t], str(index), start_pos=index)
            for index, t in enumerate(terminals)
        ]

    def derive(self, tokens, terminals, phrase: str, context=None):
        """The derivation tree of typed tokens with their terminal ids, and whether it used the
        ``context`` (the last step's displacement, or ``None``); a meaning that does not hold
        raises :class:`~adverbs.language.semantics.MeaningError` with ``column`` set; ``None``
        when the terminals do not parse (a driver that stopped at a meaning that does not hold has
        not yet seen the rest of the phrase, which may not parse either)."""
        try:
            tree = self.lark.parse(self._lark_tokens(terminals))
        except UnexpectedInput:
            return None
        builder = DerivationBuilder(self.productions, tokens, context)
        return builder.transform(tree), builder.used

    def expected(self, terminals) -> tuple[int, list[int]]:
        """Where a terminal sequence stops parsing (its length for the end) and the terminal
        ids that could come there instead."""
        try:
            self.lark.parse(self._lark_tokens(terminals))
        except UnexpectedToken as error:
            position = len(terminals) if error.token.type == END else error.token.start_pos
            return position, [
                self.terminal_id[name]
                for name in self.terminal_names + [END]
                if name in error.accepts
            ]
        return len(terminals), []

    def _ambiguity_error(self, message: str) -> GrammarFileError:
        involved = set()
        names = list(self.category_of_symbol.items()) + [
            (name, category)
            for name, categories_ in zip(self.terminal_names, self.terminal_sets)
            for category in categories_
        ]
        for name, category in names:
            if re.search(rf"(?<![\w]){re.escape(name)}(?![\w])", message):
                involved.add(category)
        entries = [entry for entry in self.lexicon.entries if entry.category in involved]
        by_category: dict[str, list] = {}
        for entry in entries:
            by_category.setdefault(str(entry.category), []).append(entry)
        named = "; ".join(
            f"{category}: "
            + ", ".join(f"{e.text!r} ({e.source[0]}:{e.source[1]})" for e in group[:2])
            + (f" and {len(group) - 2} more" if len(group) > 2 else "")
            for category, group in sorted(by_category.items())
        )
        path, line = entries[-1].source if entries else (self.lexicon.sources[-1], 0)
        return GrammarFileError(
            "the lexicon makes the grammar ambiguous: a phrase could be derived in two ways "
            f"(an LALR(1) conflict among {', '.join(sorted(by_category)) or 'its categories'}); "
            f"entries involved: {named or '(none)'}",
            path,
            line,
            entries[-1].column if entries else 0,
        )


__all__ = ["ParseTable", "closure", "combinations", "symbol_name", "END"]
