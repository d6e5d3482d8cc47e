"""JSON read within bounds, for files people exchange (model files).

Python's :func:`json.loads` recurses once per level of nesting (a file nested 100,000 deep
raises ``RecursionError``), converts integers of any length (over 4300 digits it raises
``ValueError``) and accepts ``NaN`` and ``Infinity``. :func:`loads` refuses nesting deeper than
its ``max_depth`` before parsing, with the line and column, and keeps oversized numbers and
the non-finite constants as :class:`Unreadable` markers, so that the reader checking the
document's types can name the key that holds one. A key given twice in one object is refused
(the standard parser keeps the last silently).

:func:`is_prefix` tells the start of a JSON text cut short (a write interrupted half way) from
text that no continuation would make JSON, so that a journal repairs only what it wrote itself.
"""

from __future__ import annotations

import json
import re
from typing import Any

__all__ = ["BoundedJSONError", "Unreadable", "loads", "is_prefix", "MAX_DEPTH", "MAX_INT_DIGITS"]

MAX_DEPTH = 16
"""Nesting of arrays and objects at most."""
MAX_INT_DIGITS = 20
"""Digits of an integer at most."""
MAX_NUMBER_CHARS = 64
"""Characters of any number at most."""

# A string (escapes included) or a bracket: counting brackets outside strings gives the depth.
_TOKENS = re.compile(r'"(?:[^"\\]|\\.)*"|[\[\]{}]')


class BoundedJSONError(ValueError):
    """Text that is not JSON, or JSON beyond the bounds; ``line`` and ``column`` are 1-based.

    ``bound`` is true when the text is refused for its nesting, not for its syntax.
    """

    def __init__(
        self, message: str, line: int | None = None, column: int | None = None, bound: bool = False
    ):
        self.message = message
        self.line = line
        self.column = column
        self.bound = bound
        super().__init__(message if line is None else f"{line}:{column}: {message}")


class Unreadable:
    """A JSON number or constant the reader refuses: ``what`` says what it was."""

    def __init__(self, what: str):
        self.what = what

    def __repr__(self) -> str:
        return f"<{self.what}>"


def _int(text: str):
    digits = len(text.lstrip("-"))
    if digits > MAX_INT_DIGITS:
        return Unreadable(f"an integer of {digits} digits (more than {MAX_INT_DIGITS})")
    return int(text)


def _float(text: str):
    if len(text) > MAX_NUMBER_CHARS:
        return Unreadable(
            f"a number written with {len(text)} characters (more than {MAX_NUMBER_CHARS})"
        )
    return float(text)


def _constant(name: str):
    return Unreadable(f"{name}, which is not a finite number")


class _DuplicateKey(Exception):
    pass


def _unique_keys(pairs) -> dict:
    document = {}
    for key, value in pairs:
        if key in document:
            raise _DuplicateKey(key)
        document[key] = value
    return document


def _position(text: str, offset: int) -> tuple[int, int]:
    return text.count("\n", 0, offset) + 1, offset - (text.rfind("\n", 0, offset) + 1) + 1


def loads(text: str, max_depth: int = MAX_DEPTH, non_finite: bool = False) -> Any:
    """Parse ``text`` as JSON within the bounds; a :class:`BoundedJSONError` says what and where.

    With ``non_finite``, ``NaN`` and ``Infinity`` are read as floats (files that record an
    unreached distance as infinite) instead of :class:`Unreadable` markers.
    """
    depth = 0
    for match in _TOKENS.finditer(text):
        token = match.group()
        if token in "[{":
            depth += 1
            if depth > max_depth:
                line, column = _position(text, match.start())
                raise BoundedJSONError(
                    f"JSON nested more than {max_depth} deep", line, column, bound=True
                )
        elif token in "]}":
            depth -= 1
    try:
        return json.loads(
            text,
            parse_int=_int,
            parse_float=_float,
            parse_constant=float if non_finite else _constant,
            object_pairs_hook=_unique_keys,
        )
    except json.JSONDecodeError as exc:
        raise BoundedJSONError(f"not valid JSON ({exc.msg})", exc.lineno, exc.colno) from None
    except _DuplicateKey as exc:
        raise BoundedJSONError(f"the key {exc.args[0]!r} appears twice in one object") from None
    except RecursionError:  # the depth is bounded above; this is the parser's own limit
        raise BoundedJSONError("JSON nested too deep", bound=True) from None


_NUMBER_START = re.compile(r"-?(?:(?:0|[1-9][0-9]*)(?:\.[0-9]*)?(?:[eE][+-]?[0-9]*)?)?")
_NUMBER = re.compile(r"-?(?:0|[1-9][0-9]*)(?:\.[0-9]+)?(?:[eE][+-]?[0-9]+)?")
_STRING = re.compile(r'"(?:[^"\\\x00-\x1f]|\\["\\/bfnrt]|\\u[0-9a-fA-F]{4})*"')
_STRING_START = re.compile(
    r'"(?:[^"\\\x00-\x1f]|\\["\\/bfnrt]|\\u[0-9a-fA-F]{4})*'
    r"(?:\\u[0-9a-fA-F]{0,3}|\\)?"
)
_LITERALS = ("true", "false", "null", "NaN", "Infinity", "-Infinity")  # the last three: Python's
_SPACE = " \t\r\n"


def _scalar_end(text: str, at: int) -> int | None:
    """Where the string, number or literal at ``at`` ends; ``len(text)`` when the text ends
    inside it (a cut), ``None`` when it is no JSON value."""
    if text[at] == '"':
        whole = _STRING.match(text, at)
        if whole:
            return whole.end()
        start = _STRING_START.match(text, at)
        return len(text) if start.end() == len(text) else None
    for literal in _LITERALS:
        if text.startswith(literal, at):
            return at + len(literal)
        if len(text) - at < len(literal) and literal.startswith(text[at:]):
            return len(text)
    if text[at] in "-0123456789":
        if _NUMBER_START.match(text, at).end() == len(text):
            return len(text)
        whole = _NUMBER.match(text, at)
        return whole.end() if whole else None
    return None


def is_prefix(text: str) -> bool:
    """Whether ``text`` is the beginning of some JSON text, cut short before its end.

    A complete JSON text is no prefix of a longer one here: the caller tells the two apart by
    parsing first. Depth is not bounded: nothing recurses.
    """
    open_brackets: list[str] = []
    expect = "value"  # "value", "value or ]", "key", "key or }", ":", "after"
    at = 0
    while True:
        while at < len(text) and text[at] in _SPACE:
            at += 1
        if at == len(text):
            return expect != "after" or bool(open_brackets)
        char = text[at]
        if expect == "after":
            if not open_brackets:
                return False
            if char == ",":
                expect = "key" if open_brackets[-1] == "{" else "value"
            elif char == {"{": "}", "[": "]"}[open_brackets[-1]]:
                open_brackets.pop()
            else:
                return False
            at += 1
        elif expect == ":":
            if char != ":":
                return False
            expect, at = "value", at + 1
        elif expect in ("value or ]", "key or }") and char == expect[-1]:
            open_brackets.pop()
            expect, at = "after", at + 1
        elif expect.startswith("key"):
            if char != '"':
                return False
            end = _scalar_end(text, at)
            if end is None:
                return False
            expect, at = ":", end
        elif char in "{[":
            open_brackets.append(char)
            expect, at = ("key or }" if char == "{" else "value or ]"), at + 1
        else:
            end = _scalar_end(text, at)
            if end is None:
                return False
            expect, at = "after", end
