"""``adverbs coverage``: how much of what people wrote a grammar understands, and what it lacks.

``adverbs coverage --grammar NAME|PATH [--extra PATH] FILE [--json]``

FILE holds one phrase a line (UTF-8; blank lines and lines starting with ``#`` are skipped),
optionally followed by a TAB and what the phrase should give: a comma-separated raw vector on
the paper's scale (``1,-3``, ``1/2, 0``), then optionally ``;`` and the amounts of a quantity,
one per axis in its unit with ``_`` where none (``0,2;_,0.04``: "4 cm to the right"), or
``ERR`` when it must be refused. A raw vector without amounts expects none. A third column,
after another TAB, is the correction the phrase is said after ("once more" after "much
higher"). A comment line ``# family: NAME`` starts a family of phrases, counted apart.

The command prints the share of phrases the grammar parses, the share of the lines with an
expectation that meet it (and per family), every mismatch, the rejections grouped by error
type (with an example each), and the unknown words by frequency: the words to add to a grammar
file first.

Exit status: 0 when every line meets its expectation (a line without one is expected to
parse), 1 when any does not, 2 on a usage error, an unreadable FILE, a malformed expectation
(with its line) or a grammar-file error.
"""

from __future__ import annotations

import argparse
import json
from collections import Counter
from dataclasses import dataclass, field
from fractions import Fraction
from pathlib import Path

from adverbs import AdverbError, PhraseError, load_grammar
from adverbs.cli.options import EXIT_OK, EXIT_REJECTED
from adverbs.console.printing import fraction_text, json_number, load_with_extras

REFUSED = "ERR"


class CoverageFileError(AdverbError):
    """A line of a coverage file whose expectation cannot be read."""


@dataclass
class Line:
    number: int
    phrase: str
    expected: tuple | str | None
    raw: tuple[Fraction, ...] | None = None
    meaning: str | None = None
    error: PhraseError | None = None
    previous: str | None = None
    family: str | None = None
    amounts: tuple | None = None

    @property
    def meets(self) -> bool:
        if self.expected is None:
            return self.error is None
        if self.expected == REFUSED:
            return self.error is not None
        raw, amounts = tuple(self.expected)
        return self.raw == raw and self.amounts == amounts


@dataclass
class Report:
    grammar: str
    path: str
    lines: list[Line] = field(default_factory=list)
    unknown: Counter = field(default_factory=Counter)

    @property
    def parsed(self) -> list[Line]:
        return [line for line in self.lines if line.error is None]

    @property
    def expected(self) -> list[Line]:
        return [line for line in self.lines if line.expected is not None]

    @property
    def mismatches(self) -> list[Line]:
        return [line for line in self.expected if not line.meets]

    @property
    def families(self) -> dict[str, tuple[int, int]]:
        """Per family, ``(lines that meet their expectation, lines with one)``."""
        found: dict[str, list[int]] = {}
        for line in self.expected:
            if line.family is not None:
                counts = found.setdefault(line.family, [0, 0])
                counts[0] += line.meets
                counts[1] += 1
        return {family: (met, total) for family, (met, total) in found.items()}

    @property
    def rejections(self) -> dict[str, list[Line]]:
        groups: dict[str, list[Line]] = {}
        for line in self.lines:
            if line.error is not None:
                groups.setdefault(type(line.error).__name__, []).append(line)
        return dict(sorted(groups.items(), key=lambda item: (-len(item[1]), item[0])))


FAMILY = "# family:"


def read_lines(path: Path, axes: int) -> list[tuple]:
    """``(line number, phrase, expectation, previous correction, family)`` for each phrase of
    a coverage file."""
    found = []
    family = None
    text = path.read_text(encoding="utf-8")
    for number, line in enumerate(text.splitlines(), start=1):
        if line.lstrip().lower().startswith(FAMILY):
            family = line.split(":", 1)[1].strip() or None
            continue
        if not line.strip() or line.lstrip().startswith("#"):
            continue
        phrase, tab, rest = line.partition("\t")
        expectation, _, previous = rest.partition("\t")
        found.append(
            (
                number,
                phrase,
                _expectation(expectation.strip(), axes, path, number) if tab else None,
                previous.strip() or None,
                family,
            )
        )
    return found


def _numbers(text: str, axes: int, path: Path, number: int, what: str, blank=False):
    try:
        values = tuple(
            None if blank and value.strip() == "_" else Fraction(value.strip())
            for value in text.split(",")
        )
    except (ValueError, ZeroDivisionError):
        raise CoverageFileError(
            f"{path}:{number}: expected {what} after the tab, not {text!r}"
        ) from None
    if len(values) != axes:
        raise CoverageFileError(
            f"{path}:{number}: the grammar has {axes} axes, the expectation "
            f"{text!r} has {len(values)} values"
        )
    return values


def _expectation(text: str, axes: int, path: Path, number: int):
    if text.upper() == REFUSED:
        return REFUSED
    raw, semicolon, amounts = text.partition(";")
    what = f"a comma-separated raw vector such as 1,-3 (then ';' and amounts) or {REFUSED}"
    values = _numbers(raw, axes, path, number, what)
    measured = (
        _numbers(amounts, axes, path, number, "amounts such as _,0.04 after ';'", blank=True)
        if semicolon
        else (None,) * axes
    )
    return values, measured


def measure(grammar, path: Path) -> Report:
    """Parse every phrase of a coverage file and compare it with its expectation."""
    report = Report(grammar.name, str(path))
    entry_words = {word for entry in grammar.lexicon for word in entry.words}
    for number, phrase, expected, previous, family in read_lines(path, len(grammar.axes)):
        line = Line(number, phrase, expected, previous=previous, family=family)
        try:
            reading = grammar.parse(phrase, previous=previous)
            line.raw, line.meaning, line.amounts = reading.raw, reading.meaning, reading.amounts
        except PhraseError as error:
            line.error = error
            report.unknown.update(
                token.text.lower()
                for token in grammar.tokenize(phrase)
                if token.kind == "unknown"
                and token.text.lower() not in entry_words
                and not token.text.isdigit()
            )
        report.lines.append(line)
    return report


def _vector(values) -> str:
    return ",".join(fraction_text(value) for value in values)


def _expected_text(expected) -> str:
    if expected == REFUSED:
        return REFUSED
    raw, amounts = tuple(expected)
    text = _vector(raw)
    if any(a is not None for a in amounts):
        text += ";" + ",".join("_" if a is None else fraction_text(a) for a in amounts)
    return text


def _got_text(line: Line) -> str:
    text = _vector(line.raw)
    if line.amounts and any(a is not None for a in line.amounts):
        text += ";" + ",".join("_" if a is None else fraction_text(a) for a in line.amounts)
    return text


def _share(part: int, whole: int) -> str:
    return f"{part}/{whole} ({100 * part / whole:.1f}%)" if whole else "0/0"


def format_report(report: Report) -> str:
    total = len(report.lines)
    met = len(report.expected) - len(report.mismatches)
    lines = [
        f"coverage of {report.path} with grammar {report.grammar}: {total} phrases",
        f"parsed:   {_share(len(report.parsed), total)}",
        f"matches:  {_share(met, len(report.expected))} of the lines with an expected vector "
        f"or {REFUSED}",
    ]
    for family, (met, whole) in report.families.items():
        lines.append(f"  {family}: {_share(met, whole)}")
    if report.mismatches:
        lines.append(f"mismatches ({len(report.mismatches)}):")
        for line in report.mismatches:
            expected = _expected_text(line.expected)
            got = (
                f"refused: {type(line.error).__name__} at column {line.error.column}: "
                f"{line.error.message}"
                if line.error
                else f"got {_got_text(line)} ({line.meaning})"
            )
            after = f" after {line.previous!r}" if line.previous else ""
            lines.append(
                f"  line {line.number}: {line.phrase!r}{after}  expected {expected}  {got}"
            )
    if report.rejections:
        lines.append("rejections by error type:")
        for kind, group in report.rejections.items():
            example = group[0]
            assert example.error is not None  # a rejection is a line with an error
            lines.append(
                f"  {kind:24} {len(group):5}   e.g. line {example.number} {example.phrase!r} "
                f"(column {example.error.column})"
            )
    if report.unknown:
        lines.append("unknown words by frequency:")
        lines.append(
            "  " + ", ".join(f"{word} {count}" for word, count in report.unknown.most_common())
        )
    return "\n".join(lines)


def report_to_json(report: Report) -> dict:
    def line_json(line: Line) -> dict:
        item = {"line": line.number, "phrase": line.phrase}
        if line.previous is not None:
            item["after"] = line.previous
        if line.family is not None:
            item["family"] = line.family
        if line.expected is not None:
            if line.expected == REFUSED:
                item["expected"] = REFUSED
            else:
                raw, amounts = tuple(line.expected)
                item["expected"] = [json_number(v) for v in raw]
                item["expected_amounts"] = [None if a is None else json_number(a) for a in amounts]
        if line.error is not None:
            item["error"] = {
                "type": type(line.error).__name__,
                "message": line.error.message,
                "column": line.error.column,
            }
        else:
            item["raw"] = [json_number(v) for v in line.raw or ()]
            item["amounts"] = [None if a is None else json_number(a) for a in line.amounts or ()]
            item["meaning"] = line.meaning
        return item

    return {
        "grammar": report.grammar,
        "file": report.path,
        "phrases": len(report.lines),
        "parsed": len(report.parsed),
        "expected": len(report.expected),
        "matched": len(report.expected) - len(report.mismatches),
        "families": {
            family: {"matched": met, "expected": whole}
            for family, (met, whole) in report.families.items()
        },
        "mismatches": [line_json(line) for line in report.mismatches],
        "rejections": {kind: len(group) for kind, group in report.rejections.items()},
        "rejected": [line_json(line) for group in report.rejections.values() for line in group],
        "unknown_words": [[word, count] for word, count in report.unknown.most_common()],
    }


def register(subparsers) -> None:
    """Add the ``coverage`` sub-command to ``subparsers``."""
    parser = subparsers.add_parser(
        "coverage",
        help="measure how many phrases of a file a grammar understands",
        description="Parse every phrase of FILE (one a line, optionally TAB and the expected raw "
        "vector or ERR) and report the share parsed, the share matching, the mismatches, the "
        "rejections by error type and the unknown words. Exit status: 0 every line met its "
        "expectation, 1 some did not, 2 usage, file or grammar error.",
    )
    parser.add_argument(
        "--grammar",
        "-g",
        required=True,
        metavar="NAME|PATH",
        help="a shipped grammar's name or the path of a grammar file",
    )
    parser.add_argument(
        "--extra",
        action="append",
        default=[],
        metavar="PATH",
        help="an extra axis file loaded over the grammar (repeatable)",
    )
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument("file", metavar="FILE", help="phrases, one a line")
    parser.set_defaults(func=run_coverage)


def run_coverage(args: argparse.Namespace) -> int:
    grammar = load_with_extras(load_grammar, args.grammar, args.extra)
    try:
        report = measure(grammar, Path(args.file))
    except UnicodeDecodeError as error:
        raise CoverageFileError(
            f"{args.file}: not UTF-8 text ({error.reason} at byte {error.start})"
        ) from None
    if args.json:
        print(json.dumps(report_to_json(report), ensure_ascii=False))
    else:
        print(format_report(report))
    return EXIT_OK if all(line.meets for line in report.lines) else EXIT_REJECTED
