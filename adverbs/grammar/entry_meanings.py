"""What a lexicon entry's ``{...}`` means, checked against its category.

``{AXIS ±N, ...}`` is a displacement (an adverb), ``{scale Q}`` a degree word, ``{comparative}``
a degree word of scale 1 that compares ("more"), ``{previous Q}`` / ``{previous more}`` /
``{previous less}`` a reference to the last step (optionally ``| AXIS ±N``: its meaning when
there is none), and ``{verb}``, ``{conj}``, ``{restate}``, ``{contrast}``, ``{frame}``,
``{repair}`` the words that name a skill, join, frame or repair.
"""

from __future__ import annotations

from collections.abc import Callable
from fractions import Fraction

from adverbs.errors import GrammarFileError
from adverbs.language.categories import (
    ADVERB,
    CONJ,
    CONTRAST,
    DESCRIPTION,
    FRAME,
    POSITIVE,
    REPAIR,
    Category,
    Functor,
    S,
    is_adverb,
)
from adverbs.language.meanings import Previous
from adverbs.language.semantics import Scale, Shift, Skill, Word

__all__ = ["entry_meaning", "is_adverb_category", "is_scale_category", "KNOWN"]

LEXICAL_ADVERB_FEATURES = frozenset({None, POSITIVE, DESCRIPTION})


def _fault(statement, message: str, expected=()) -> GrammarFileError:
    return GrammarFileError(message, statement.path, statement.line, statement.column, expected)


def is_adverb_category(category: Category) -> bool:
    r"""Whether ``category`` is ``S\S`` without features (a plain skill modifier)."""
    return category == ADVERB


def is_scale_category(category: Category) -> bool:
    r"""Whether ``category`` is a functor between adverb categories (``(S\S)/(S\S)``,
    ``(S\S)[d]/(S\S)[p]``, ...) or between such functors (``((S\S)/(S\S))/((S\S)/(S\S))``)."""
    if not isinstance(category, Functor) or category.feature is not None:
        return False
    if is_adverb(category.result) and is_adverb(category.argument):
        return True
    return is_scale_category(category.result) and is_scale_category(category.argument)


_WORD_KINDS: dict[str, tuple[tuple[Category, ...], Callable[[str], object]]] = {
    "verb": ((S,), Skill),
    "conj": ((CONJ,), Word),
    "restate": ((CONJ,), lambda word: Word(word, restates=True)),
    "contrast": ((CONTRAST, CONTRAST / CONTRAST), Word),
    "frame": ((FRAME,), Word),
    "repair": ((REPAIR,), Word),
}
KNOWN = ("scale", "comparative", "previous", *_WORD_KINDS)
COMPARATIVES = {"more": 1, "less": -1}


def entry_meaning(statement, category: Category, meaning_terms, axes: dict[str, int]):
    """The kind and meaning an entry's terms denote, checked against its category."""
    path = statement.path
    terms, fallback = meaning_terms
    heads = [name for name, _, _, _ in terms]
    if fallback is not None and heads != ["previous"]:
        line, column = fallback[0][2], fallback[0][3]
        raise GrammarFileError(
            "only a reference to the last step ({previous ...}) has a meaning after '|'",
            path,
            line,
            column,
        )
    if heads and heads[0] in _WORD_KINDS and len(heads) == 1 and terms[0][1] is None:
        kind = "conj" if heads[0] == "restate" else heads[0]
        wanted, make = _WORD_KINDS[heads[0]]
        meaning, fits, want = (
            make(statement.values[0][0]),
            category in wanted,
            " or ".join(map(str, wanted)),
        )
    elif heads == ["comparative"]:
        if terms[0][1] is not None:
            raise GrammarFileError(
                "a comparative is a degree word of scale 1: write {comparative}",
                path,
                terms[0][2],
                terms[0][3],
            )
        kind, meaning = "degree", Scale(1, 1, comparative=True)
        fits = is_scale_category(category)
        want = r"(S\S)/(S\S) or (S\S)[m]\(S\S)"
    elif heads == ["previous"]:
        kind, meaning = "context", _previous(terms[0], fallback, axes, path)
        fits = is_adverb(category) and category.feature in (None, DESCRIPTION)
        want = r"S\S or (S\S)[d]"
    elif heads == ["scale"]:
        value = terms[0][1]
        if value is None or value == 0:
            raise GrammarFileError(
                "a scale needs a non-zero number such as 1/2 (or -1 for a word "
                "that flips the direction)",
                path,
                terms[0][2],
                terms[0][3],
                ("a non-zero number",),
            )
        kind, meaning = "degree", Scale(value.numerator, value.denominator)
        fits = is_scale_category(category)
        want = r"(S\S)/(S\S), (S\S)[m]\(S\S) or (S\S)[d]/(S\S)[p]"
    else:
        kind, meaning = "adverb", _displacement(terms, axes, path)
        fits = is_adverb(category) and category.feature in LEXICAL_ADVERB_FEATURES
        want = r"S\S, (S\S)[p] or (S\S)[d]"
    if not fits:
        raise _fault(
            statement, f"a {kind} entry needs a category like {want}, not {category}", (want,)
        )
    return kind, meaning


def _displacement(terms, axes: dict[str, int], path: str) -> Shift:
    """The displacement ``{AXIS ±N, ...}`` terms give."""
    values = [Fraction(0)] * len(axes)
    known = tuple(axes) + KNOWN
    for name, number, line, column in terms:
        if name not in axes:
            raise GrammarFileError(
                f"unknown axis or meaning {name!r} (known: {', '.join(known)})",
                path,
                line,
                column,
                known,
            )
        if not isinstance(number, Fraction):
            raise GrammarFileError(
                f"axis {name!r} needs a signed amount such as +2",
                path,
                line,
                column + len(name),
                ("a number such as +2",),
            )
        values[axes[name]] += number
    return Shift.from_fractions(values)


def _previous(term, fallback, axes, path: str) -> Previous:
    """``{previous Q}``, ``{previous more}`` or ``{previous less}``, with its fallback."""
    _, value, line, column = term
    otherwise = None if fallback is None else _displacement(fallback, axes, path)
    if otherwise is not None and otherwise.is_zero:
        raise GrammarFileError("the meaning after '|' moves no axis", path, line, column)
    if isinstance(value, str):
        if value not in COMPARATIVES:
            raise GrammarFileError(
                f"{{previous {value}}}: expected a number, 'more' or 'less'",
                path,
                line,
                column + len("previous") + 1,
                ("a number", "more", "less"),
            )
        return Previous(None, COMPARATIVES[value], otherwise)
    if value is None or value == 0:
        raise GrammarFileError(
            "a reference to the last step needs a non-zero multiple: {previous 1}, "
            "{previous -1/2}, {previous more}",
            path,
            line,
            column,
        )
    return Previous(value, 0, otherwise)
