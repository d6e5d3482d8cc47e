"""Reading a TOML table key by key, each value checked, each mistake placed.

:func:`key_positions` finds the line and column of every ``key = value`` of a TOML text (the
standard library's reader keeps none), and :class:`TableReader` takes the values of one table,
refusing a value of the wrong type or outside its range, and any key it did not take (naming
the key meant when one is close), with :class:`~adverbs.skills.study.errors.StudyFileError` at
the key's line.
"""

from __future__ import annotations

import difflib
import re
from pathlib import Path
from typing import Any

from adverbs.skills.study.errors import StudyFileError

__all__ = ["key_positions", "TableReader"]


_HEADER = re.compile(r"\s*(\[\[?)\s*([A-Za-z0-9_.\- ]+?)\s*\]\]?\s*(#.*)?$")
_KEY = re.compile(r"(\s*)([A-Za-z0-9_-]+)\s*=")


def key_positions(text: str) -> dict[tuple[str, int, str], tuple[int, int]]:
    """``(table, occurrence, key) -> (line, column)`` of every ``key = value`` line, where
    ``table`` is the dotted table name ("" at the top) and ``occurrence`` counts the tables of an
    array of tables (``[[checks.pair]]``) from 0. A table header itself is listed with key ""."""
    positions: dict[tuple[str, int, str], tuple[int, int]] = {}
    table, occurrence = "", 0
    seen: dict[str, int] = {}
    quote = None
    for number, line in enumerate(text.splitlines(), start=1):
        if quote is not None:
            if line.count(quote) % 2 == 1:
                quote = None
            continue
        header = _HEADER.match(line)
        if header:
            table = ".".join(part.strip() for part in header.group(2).split("."))
            occurrence = seen.get(table, -1) + 1 if header.group(1) == "[[" else 0
            seen[table] = occurrence
            positions[(table, occurrence, "")] = (number, len(line) - len(line.lstrip()) + 1)
            continue
        key = _KEY.match(line)
        if key:
            positions.setdefault((table, occurrence, key.group(2)), (number, len(key.group(1)) + 1))
            rest = line[key.end() :]
            for marker in ('"""', "'''"):
                if rest.count(marker) % 2 == 1:
                    quote = marker
    return positions


class TableReader:
    """Takes the values of one table of the file, checking each and knowing where it is."""

    def __init__(self, path: Path, positions, data: dict, table: str = "", occurrence: int = 0):
        self.path, self.positions, self.data = path, positions, data
        self.table, self.occurrence = table, occurrence
        self.taken: set[str] = set()

    def where(self, key: str = "") -> tuple[int | None, int | None]:
        found = self.positions.get((self.table, self.occurrence, key))
        if found is None:
            found = self.positions.get((self.table, self.occurrence, ""))
        return found if found is not None else (None, None)

    def fail(self, key: str, message: str):
        line, column = self.where(key)
        name = f"{self.table}.{key}" if self.table and key else key or f"[{self.table}]"
        raise StudyFileError(self.path, line, column, f"{name}: {message}")

    def take(self, key: str, kind: type | tuple, default: Any) -> Any:
        self.taken.add(key)
        if key not in self.data:
            return default
        value = self.data[key]
        kinds = kind if isinstance(kind, tuple) else (kind,)
        if isinstance(value, bool) and bool not in kinds or not isinstance(value, kinds):
            names = {str: "text", int: "a whole number", float: "a number", bool: "true or false"}
            wanted = " or ".join(names.get(k, k.__name__) for k in kinds)
            self.fail(key, f"must be {wanted}, got {value!r}")
        return value

    def whole(self, key: str, default: int, low: int = 0, high: int = 10**9) -> int:
        value = self.take(key, int, default)
        if not low <= value <= high:
            self.fail(key, f"must be a whole number from {low} to {high}, got {value}")
        return value

    def number(self, key: str, default: float, low: float = 0.0, high: float = 1e9) -> float:
        value = float(self.take(key, (int, float), default))
        if not low <= value <= high:
            self.fail(key, f"must be a number from {low:g} to {high:g}, got {value:g}")
        return value

    def choice(self, key: str, default: str, choices) -> str:
        value = self.take(key, str, default)
        if value not in choices:
            self.fail(key, f"must be one of {', '.join(map(repr, choices))}, got {value!r}")
        return value

    def text(self, key: str, default: str, longest: int = 20_000) -> str:
        value = self.take(key, str, default)
        if len(value) > longest:
            self.fail(key, f"is {len(value)} characters long, more than {longest}")
        return value.strip()

    def pattern(self, key: str, default: str, rule: re.Pattern, what: str) -> str:
        value = self.take(key, str, default)
        if value and not rule.fullmatch(value):
            self.fail(key, f"must be {what}, got {value!r}")
        return value

    def vector(self, key: str) -> tuple[float, ...]:
        value = self.take(key, list, None)
        if value is None:
            self.fail(key, "is missing")
        if not value or not all(
            isinstance(v, (int, float)) and not isinstance(v, bool) for v in value
        ):
            self.fail(key, f"must be a list of numbers, got {value!r}")
        return tuple(float(v) for v in value)

    def table_of(self, key: str) -> TableReader:
        value = self.take(key, dict, {})
        table = f"{self.table}.{key}" if self.table else key
        return TableReader(self.path, self.positions, value, table)

    def finish(self, known: tuple[str, ...] = ()) -> None:
        """Refuse any key nobody took."""
        for key in self.data:
            if key not in self.taken and key not in known:
                close = difflib.get_close_matches(key, sorted(self.taken), n=1)
                hint = f"; did you mean {close[0]!r}?" if close else ""
                self.fail(key, f"unknown key{hint}")
