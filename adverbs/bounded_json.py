"""JSON read within bounds, for files people exchange (model files).

Python's :func:`json.loads` recurses once per level of nesting (a file nested 100,000 deep
raises ``RecursionError``), converts integers of any length (over 4300 digits it raises
``ValueError``) and accepts ``NaN`` and ``Infinity``. :func:`loads` refuses nesting deeper than
its ``max_depth`` before parsing, with the line and column, and keeps oversized numbers and
the non-finite constants as :class:`Unreadable` markers, so that the reader checking the
document's types can name the key that holds one. A key given twice in one object is refused
(the standard parser keeps the last silently).
"""

from __future__ import annotations

import json
import re
from typing import Any

__all__ = ["BoundedJSONError", "Unreadable", "loads", "MAX_DEPTH", "MAX_INT_DIGITS"]

MAX_DEPTH = 16
MAX_INT_DIGITS = 20
MAX_NUMBER_CHARS = 64

# A string (escapes included) or a bracket: counting brackets outside strings gives the depth.
_TOKENS = re.compile(r'"(?:[^"\\]|\\.)*"|[\[\]{}]')


class BoundedJSONError(ValueError):
    """Text that is not JSON, or JSON beyond the bounds; ``line`` and ``column`` are 1-based."""

    def __init__(self, message: str, line: int | None = None, column: int | None = None):
        self.message = message
        self.line = line
        self.column = column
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
        return Unreadable(f"a number written with {len(text)} characters (more than "
                          f"{MAX_NUMBER_CHARS})")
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


def loads(text: str, max_depth: int = MAX_DEPTH) -> Any:
    """Parse ``text`` as JSON within the bounds; a :class:`BoundedJSONError` says what and where."""
    depth = 0
    for match in _TOKENS.finditer(text):
        token = match.group()
        if token in "[{":
            depth += 1
            if depth > max_depth:
                line, column = _position(text, match.start())
                raise BoundedJSONError(f"JSON nested more than {max_depth} deep", line, column)
        elif token in "]}":
            depth -= 1
    try:
        return json.loads(text, parse_int=_int, parse_float=_float, parse_constant=_constant,
                          object_pairs_hook=_unique_keys)
    except json.JSONDecodeError as exc:
        raise BoundedJSONError(f"not valid JSON ({exc.msg})", exc.lineno, exc.colno) from None
    except _DuplicateKey as exc:
        raise BoundedJSONError(f"the key {exc.args[0]!r} appears twice in one object") from None
    except RecursionError:  # the depth is bounded above; this is the parser's own limit
        raise BoundedJSONError("JSON nested too deep") from None
