r"""Reading grammar files (``*.ccg``) into statements, with file, line and column on every fault.

The format, one statement a line, ``#`` starts a comment::

    grammar fetch-slide                     # the grammar's name
    include core                            # another file: a shipped name or a relative path
    axis vertical: higher / lower           # an axis and its (positive, negative) pole words
    start S, S\S                            # root categories (core)
    coordinate S\S                          # categories a coordinator joins (core)
    trailing ".", "!", "?"                  # punctuation ignored at the end of a phrase (core)
    refuse not, never : "why"               # words refused with a reason of their own
    filler please, "can you"                # words that add nothing and are dropped
    higher, "further up" := S\S {vertical +2}   # lexicon entry: words := category {meaning}
    override "too far" := (S\S)[d] {vertical -2}  # replace the entries for these words
    unit m: m, metre, metres                 # a unit and the words that name it
    unit cm = 1/100 m: cm, centimetres       # a unit that converts to another
    measure vertical in m up to 0.52         # an axis's unit and its largest quantity

A word list holds bare words or quoted phrases (``"to the left"``, ``","``). A meaning is one of
``{AXIS ±N, ...}`` (a displacement on the paper's scale), ``{scale Q}`` (a degree word; Q an
integer or a fraction such as ``1/2``, negative for a word that flips the direction such as
"too" or "less"), ``{verb}`` (a skill verb), ``{conj}`` (a coordinator), ``{contrast}`` ("not"
in "higher, not lower"), ``{frame}`` ("it was" before a description), ``{repair}`` (a repair
marker such as "no" in "up, no, down"), ``{restate}`` (a coordinator after which a conjunct
that names an axis again says the last word on it: the comma), ``{comparative}`` ("more": a
degree word of scale 1 that compares), and ``{previous Q}``, ``{previous more}`` or
``{previous less}`` (a reference to the last step, see :mod:`adverbs.language.meanings`),
optionally followed by ``| AXIS ±N, ...``: what the entry means when there is no last step.

Quantities: ``unit NAME: words`` declares a base unit (a kind of quantity: ``m``, ``s``),
``unit NAME = FACTOR OTHER: words`` a unit worth ``FACTOR`` of another (``FACTOR`` an
integer, a decimal or a fraction), and ``measure AXIS in UNIT up to MAXIMUM`` the unit an
axis's amounts are given in and the largest quantity it takes (the task's range). The same words may
have entries of several categories; the parser picks one by context (see
:mod:`adverbs.parsing.table`). An entry of words that an earlier file (the core, say) already has
adds a category to them; ``override`` replaces the earlier entries instead. The file is read by a
small LALR meta-grammar, so a malformed line gets a :class:`~adverbs.errors.GrammarFileError` naming
the file, line, column and what was expected.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path
from typing import Any

from lark import Lark, Token, Tree
from lark.exceptions import UnexpectedCharacters, UnexpectedEOF, UnexpectedInput, UnexpectedToken

from adverbs.errors import CategorySyntaxError, GrammarFileError
from adverbs.language.categories import Category

META_GRAMMAR = r"""
start: _NL* (statement _NL+)* statement?

statement: "grammar" NAME                                   -> grammar
         | "include" NAME                                   -> include
         | "axis" NAME ":" phrase "/" phrase                -> axis
         | "start" CATEGORY ("," CATEGORY)*                 -> start_categories
         | "coordinate" CATEGORY ("," CATEGORY)*            -> coordinate
         | "trailing" phrase ("," phrase)*                  -> trailing
         | "refuse" phrase ("," phrase)* ":" STRING         -> refuse
         | "filler" phrase ("," phrase)*                    -> filler
         | phrase ("," phrase)* _DEFINES CATEGORY meaning   -> entry
         | "override" phrase ("," phrase)* _DEFINES CATEGORY meaning -> override
         | "unit" NAME ["=" NUMBER NAME] ":" phrase ("," phrase)*  -> unit
         | "measure" NAME ("," NAME)* "in" NAME "up" "to" NUMBER -> measure

phrase: STRING | WORD
meaning: "{" terms ["|" terms] "}"
terms: term ("," term)*
term: NAME [NUMBER | NAME]

_DEFINES: ":="
NAME: /[A-Za-z_][A-Za-z0-9_.\-]*/
WORD: /[^\W\d_][\w']*/
STRING: /"[^"\n]+"/
CATEGORY: /[A-Za-z(][A-Za-z0-9_()\[\]\/\\]*/
NUMBER: /[+-]?[0-9]+(\.[0-9]+)?(\/[0-9]+)?/
COMMENT: /#[^\n]*/
_NL: /(\r?\n)+/

%ignore /[ \t\f]+/
%ignore COMMENT
"""

_TERMINAL_NAMES = {
    "NAME": "a name",
    "WORD": "a word",
    "STRING": 'a quoted phrase such as "to the left"',
    "CATEGORY": r"a category such as S\S",
    "NUMBER": "a number such as +2, 1/2 or 0.0254",
    "_NL": "the end of the line",
    "$END": "the end of the file",
    "COLON": "':'",
    "COMMA": "','",
    "SLASH": "'/'",
    "LBRACE": "'{'",
    "RBRACE": "'}'",
    "_DEFINES": "':='",
    "EQUAL": "'='",
    "VBAR": "'|'",
}

_META_PARSER = Lark(META_GRAMMAR, parser="lalr", propagate_positions=False, maybe_placeholders=True)


@dataclass(frozen=True)
class Statement:
    """One statement of a grammar file."""

    kind: str
    values: tuple
    path: str
    line: int
    column: int

    @property
    def source(self) -> tuple[str, int]:
        return (self.path, self.line)


def _readable(expected: Iterable[str]) -> tuple[str, ...]:
    names = []
    for name in sorted(expected):
        if name.startswith("__ANON"):
            continue
        names.append(_TERMINAL_NAMES.get(name, repr(name.lower()) if name.isupper() else name))
    return tuple(dict.fromkeys(names))


def read_grammar_file(path: str | Path) -> list[Statement]:
    """Read one grammar file into its statements.

    Raises
    ------
    GrammarFileError
        If the file cannot be read or is malformed (with line, column and what was expected).
    """
    path = str(path)
    try:
        text = Path(path).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as error:
        raise GrammarFileError(f"cannot read grammar file: {error}", path) from None
    return parse_grammar_text(text, path)


def parse_grammar_text(text: str, path: str = "<string>") -> list[Statement]:
    """Parse the text of a grammar file; ``path`` is only used in messages."""
    if not text.endswith("\n"):
        text += "\n"
    try:
        tree = _META_PARSER.parse(text)
    except UnexpectedInput as error:
        raise _file_error(error, text, path) from None
    return [_statement(node, path) for node in tree.children]


def _file_error(error: UnexpectedInput, text: str, path: str) -> GrammarFileError:
    line, column = getattr(error, "line", 0), getattr(error, "column", 0)
    if isinstance(error, UnexpectedCharacters):
        expected = _readable(error.allowed or ())
        at = error.pos_in_stream
        found = repr(text[at]) if at is not None and at < len(text) else "end of file"
        message = f"unexpected character {found}"
    elif isinstance(error, UnexpectedToken):
        expected = _readable(error.expected)
        token = error.token
        if token.type == "$END":
            found = "end of file"
            lines = text.splitlines()
            line, column = len(lines), len(lines[-1]) + 1 if lines else 1
        elif token.type == "_NL":
            found = "end of line"
        else:
            found = repr(str(token))
        message = f"unexpected {found}"
    elif isinstance(error, UnexpectedEOF):
        expected = _readable(error.expected)
        lines = text.splitlines()
        line, column = len(lines), len(lines[-1]) + 1 if lines else 1
        message = "unexpected end of file"
    else:
        expected = ()
        message = str(error)
    if line is None or line < 1:
        line, column = 1, 1
    if expected:
        message += "; expected " + " or ".join(expected)
    return GrammarFileError(message, path, line, column, expected)


def _leaf(child: Token | Tree[Token]) -> Token:
    """A token of the meta-grammar's tree where the meta-grammar puts one."""
    assert isinstance(child, Token), child
    return child


def _branch(child: Token | Tree[Token] | None) -> Tree[Token]:
    """A subtree of the meta-grammar's tree where the meta-grammar puts one."""
    assert isinstance(child, Tree), child
    return child


def _position(token: Token) -> tuple[int, int]:
    # lark's lexer gives every token it makes a line and a column (its type allows None only
    # for tokens made by hand).
    assert token.line is not None and token.column is not None, token
    return token.line, token.column


def _phrase(node: Token | Tree[Token]) -> tuple[str, int, int]:
    token = _leaf(_branch(node).children[0])
    text = token[1:-1] if token.type == "STRING" else str(token)
    return (text, *_position(token))


def _category(child: Token | Tree[Token], path: str) -> Category:
    token = _leaf(child)
    try:
        return Category.parse(str(token))
    except CategorySyntaxError as error:
        line, column = _position(token)
        raise GrammarFileError(
            error.message, path, line, column + error.offset, (error.expected,)
        ) from None


def _number(child: Token | Tree[Token], path: str) -> Fraction:
    token = _leaf(child)
    try:
        return Fraction(str(token))
    except (ValueError, ZeroDivisionError):
        raise GrammarFileError(
            f"{str(token)!r} is not a number", path, *_position(token), ("a number",)
        ) from None


def _terms(node: Any, path: str) -> tuple:
    """``(name, number or word or None, line, column)`` for each term of a meaning."""
    terms = []
    for term in node.children:
        name, value = term.children
        if value is not None and value.type == "NUMBER":
            value = _number(value, path)
        elif value is not None:
            value = str(value)
        terms.append((str(name), value, name.line, name.column))
    return tuple(terms)


def _first_position(node) -> tuple[int, int]:
    for item in node.iter_subtrees_topdown() if isinstance(node, Tree) else ():
        for child in item.children:
            if isinstance(child, Token):
                return _position(child)
    return 0, 0


def _statement(node: Token | Tree[Token], path: str) -> Statement:
    node = _branch(node)
    kind = str(node.data)
    children: list[Any] = list(node.children)
    line, column = _first_position(node)
    values: tuple[object, ...]
    if kind in ("grammar", "include"):
        values = (str(children[0]),)
        line, column = _position(_leaf(children[0]))
    elif kind == "axis":
        values = (str(children[0]), _phrase(children[1])[0], _phrase(children[2])[0])
        line, column = _position(_leaf(children[0]))
    elif kind in ("start_categories", "coordinate"):
        values = tuple(_category(token, path) for token in children)
    elif kind in ("trailing", "filler"):
        values = tuple(_phrase(child)[0] for child in children)
    elif kind == "refuse":
        values = (tuple(_phrase(child)[0] for child in children[:-1]), str(children[-1])[1:-1])
    elif kind == "unit":
        name, factor, other = children[0], children[1], children[2]
        words = tuple(_phrase(child) for child in children[3:])
        values = (
            str(name),
            None if factor is None else (_number(factor, path), factor.line, factor.column),
            None if other is None else (str(other), other.line, other.column),
            words,
        )
        line, column = name.line, name.column
    elif kind == "measure":
        axes = tuple((str(token), token.line, token.column) for token in children[:-2])
        unit, maximum = children[-2], children[-1]
        values = (
            axes,
            (str(unit), unit.line, unit.column),
            (_number(maximum, path), maximum.line, maximum.column),
        )
        line, column = children[0].line, children[0].column
    else:
        phrases = tuple(_phrase(child) for child in children[:-2])
        category = _category(children[-2], path)
        meaning = children[-1].children
        terms = _terms(meaning[0], path)
        fallback = None if len(meaning) < 2 or meaning[1] is None else _terms(meaning[1], path)
        values = (tuple(text for text, _, _ in phrases), category, (terms, fallback))
        line, column = phrases[0][1], phrases[0][2]
        if kind == "override":
            kind, values = "entry", (*values, True)
        else:
            values = (*values, False)
    return Statement(kind, values, path, line, column)
