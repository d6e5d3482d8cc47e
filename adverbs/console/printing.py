"""Printers for readings, errors, grammars and lexicons: each returns a string or a JSON dict.

The JSON object of a parsed phrase (``adverbs parse --json``, one object a line)::

    {"phrase": "a little higher and much more to the left",
     "grammar": "fetch-slide",
     "axes": ["vertical", "horizontal"],
     "raw": [1, -3],                     # numbers: int when integral, else float
     "normalized": [0.3333333333333333, -1.0],   # always floats
     "exact": {"raw": ["1", "-3"], "normalized": ["1/3", "-1"], "amounts": [null, null]},
     "amounts": [null, null],            # per axis the measured change in its unit, or null
     "units": ["m", "m"],                # the unit of each axis's amounts (null: none)
     "meaning": "1·higher + 3·left",
     "tokens": [{"text": "a little", "column": 1, "category": "(S\\\\S)/(S\\\\S)"}, ...],
     "derivation": {"category": ..., "rule": ..., "meaning": ..., "children": [...]}}

Raw values are on the paper's scale (a bare adverb 2, a small degree 1, a large one 3), so they
are plain integers for almost every phrase; a stacked degree ("much much higher" = 9/2) gives a
float, exact in binary for the shipped scales, and ``exact`` always holds the fractions as
``"a/b"`` text for consumers that need exact values. A rejected phrase gives::

    {"phrase": "higer", "error": {"type": "UnknownWordError", "message": "...", "column": 1,
                                  "suggestions": ["higher"]}}

and a phrase with several readings of different meaning gives the error
``AmbiguousPhraseError`` plus ``"readings": [<one object as above per reading>]``.

A phrase parsed after another correction (``adverbs parse --after PREVIOUS``, the REPL after a
phrase) also says so::

    "context": {"previous": "much higher", "raw": [0, 3], "amounts": [null, null],
                "used": true}

``used`` is whether the phrase's meaning refers to the last step ("a bit less", "once more");
``amounts`` of "4 cm to the right" on Fetch Slide are ``[null, 0.04]``.

Text from files and from people (a phrase or a labeller's name in a label file, a word of a
grammar file, a line typed) can hold characters a terminal obeys rather than shows: ESC and
the CSI and OSC sequences it starts (colours, window titles, hyperlinks, the clipboard), the C1
controls, carriage returns, and the bidirectional overrides that show text in another order
than it is stored. :func:`escape_controls` writes each as a ``\\uXXXX`` escape; the command
line passes everything it prints through it (:class:`adverbs.console.lines.EscapingStream`), so no
printer has to remember. The escape is the JSON one, so a JSON answer stays JSON of the same
value.
"""

from __future__ import annotations

import json
import os
import re
from collections.abc import Sequence
from fractions import Fraction

from adverbs.errors import AdverbError, AmbiguousPhraseError
from adverbs.language.derivation import describe_meaning

# Terminal safety ----------------------------------------------------------------------------

# C0 controls but tab and line feed, DEL, C1, the bidirectional marks, embeddings, overrides
# and isolates, and the line and paragraph separators.
_CONTROLS = re.compile("[\x00-\x08\x0b-\x1f\x7f-\x9f\u061c\u200e\u200f\u2028-\u202e\u2066-\u2069]")


def _escape(match: re.Match) -> str:
    return f"\\u{ord(match.group()):04x}"


def escape_controls(text: str) -> str:
    """``text`` with every character a terminal would obey written as ``\\uXXXX``.

    Tabs and line feeds stay; so does one carriage return ending ``text``, which brings the
    cursor back for a progress line and can overwrite nothing. The escapes are plain ASCII,
    so escaping twice changes nothing.
    """
    if text.endswith("\r"):
        return _CONTROLS.sub(_escape, text[:-1]) + "\r"
    return _CONTROLS.sub(_escape, text)


# Numbers ------------------------------------------------------------------------------------


def fraction_text(value) -> str:
    """``1/3``, ``-3``, ``9/2``: an exact value as text."""
    value = Fraction(value)
    return (
        str(value.numerator) if value.denominator == 1 else f"{value.numerator}/{value.denominator}"
    )


def json_number(value) -> int | float:
    """An exact value as a JSON number: an int when integral, else the nearest float."""
    value = Fraction(value)
    return value.numerator if value.denominator == 1 else float(value)


# Readings -----------------------------------------------------------------------------------


def reading_tokens(reading) -> list:
    """The lexical tokens of a reading, from its derivation's leaves."""
    return list(reading.derivation.leaves())


def _amounts(values, exact: bool = False) -> list:
    return [None if v is None else fraction_text(v) if exact else json_number(v) for v in values]


def context_to_json(reading, when_used: bool = False) -> dict | None:
    """What a reading was said after, or ``None`` (also when it does not refer to it, with
    ``when_used``)."""
    previous = getattr(reading, "previous", None)
    if previous is None or (when_used and not reading.used_context):
        return None
    return {
        "previous": previous.phrase,
        "raw": [json_number(v) for v in previous.raw],
        "amounts": _amounts(previous.amounts),
        "used": bool(reading.used_context),
    }


def reading_to_json(grammar, phrase: str, reading, context_when_used: bool = False) -> dict:
    """The JSON object of one parsed phrase (see the module docstring)."""
    answer = {
        "phrase": phrase,
        "grammar": grammar.name,
        "axes": list(grammar.axes),
        "raw": [json_number(v) for v in reading.raw],
        "normalized": [float(v) for v in reading.normalized],
        "amounts": _amounts(reading.amounts),
        "units": list(reading.units),
        "exact": {
            "raw": [fraction_text(v) for v in reading.raw],
            "normalized": [fraction_text(v) for v in reading.normalized],
            "amounts": _amounts(reading.amounts, exact=True),
        },
        "meaning": reading.meaning,
        "tokens": [
            {"text": leaf.text, "column": leaf.column, "category": str(leaf.category)}
            for leaf in reading_tokens(reading)
        ],
        "derivation": reading.derivation.to_json(),
    }
    context = context_to_json(reading, context_when_used)
    if context is not None:
        answer["context"] = context
    return answer


def error_to_json(phrase: str, error) -> dict:
    """The JSON object of a rejected phrase."""
    detail = {
        "type": type(error).__name__,
        "message": getattr(error, "message", str(error)),
        "column": getattr(error, "column", None),
    }
    for extra in ("suggestions", "expected"):
        values = getattr(error, extra, None)
        if values:
            detail[extra] = list(values)
    return {"phrase": phrase, "error": detail}


def ambiguity_to_json(grammar, phrase: str, error) -> dict:
    answer = error_to_json(phrase, error)
    answer["readings"] = [reading_to_json(grammar, phrase, r) for r in error.readings]
    return answer


def format_vector_table(grammar, reading) -> str:
    measured = any(a is not None for a in reading.amounts)
    rows = [("axis", "raw", "normalized", "amount")[: 4 if measured else 3]]
    for axis, raw, normalized, amount, unit in zip(
        grammar.axes, reading.raw, reading.normalized, reading.amounts, reading.units
    ):
        exact = fraction_text(normalized)
        shown = (
            exact if Fraction(normalized).denominator == 1 else f"{exact} = {float(normalized):.3f}"
        )
        row: tuple[str, ...] = (axis, fraction_text(raw), shown)
        if measured:
            row += ("" if amount is None else f"{float(amount):+.6g} {unit or ''}".rstrip(),)
        rows.append(row)
    return _table(rows, align="<><>"[: len(rows[0])])


def format_tokens(reading) -> str:
    rows = [("column", "word", "category")]
    rows += [(str(leaf.column), leaf.text, str(leaf.category)) for leaf in reading_tokens(reading)]
    return _table(rows, align="><<")


def format_reading(
    grammar, phrase: str, reading, *, show_derivation: bool = True, context_when_used=False
) -> str:
    """Tokens with categories, derivation, meaning and both vectors (and amounts), as text;
    the correction the phrase was said after (only when it refers to it, with
    ``context_when_used``)."""
    parts = [f"phrase: {phrase}"]
    previous = getattr(reading, "previous", None)
    if previous is not None and (reading.used_context or not context_when_used):
        how = "refers to it" if reading.used_context else "does not refer to it"
        parts.append(f"after: {previous.phrase} ({previous.meaning}); the phrase {how}")
    parts += ["tokens:", _indent(format_tokens(reading))]
    if show_derivation:
        parts += ["derivation:", _indent(reading.derivation.to_text())]
    parts += [
        f"meaning: {reading.meaning}",
        "vector:",
        _indent(format_vector_table(grammar, reading)),
    ]
    return "\n".join(parts)


def format_ambiguity(grammar, phrase: str, error, *, show_derivation: bool = True) -> str:
    readings = list(error.readings)
    parts = [f"ambiguous: {phrase!r} has {len(readings)} readings with different meanings"]
    for number, reading in enumerate(readings, 1):
        parts.append(f"--- reading {number} of {len(readings)}: {reading.meaning}")
        parts.append(format_reading(grammar, phrase, reading, show_derivation=show_derivation))
    return "\n".join(parts)


def format_error(phrase: str, error) -> str:
    """The error message, the phrase, and a caret under the column it is about."""
    message = getattr(error, "message", str(error))
    lines = [f"error: {message} ({type(error).__name__})"]
    column = getattr(error, "column", None)
    if column is not None and phrase.isprintable():
        lines.append(f"  {phrase}")
        lines.append("  " + " " * (column - 1) + f"^ column {column}")
    elif column is not None:
        lines.append(f"  {phrase!r}: column {column}")
    return "\n".join(lines)


def answer_phrase(
    grammar,
    phrase: str,
    *,
    as_json: bool,
    show_derivation: bool = True,
    previous=None,
    context_when_used: bool = False,
) -> tuple[str, bool]:
    """Parse one phrase (after ``previous``, a Reading or a phrase, when given); return the
    text to print and whether it was accepted (the answer of ``adverbs parse`` and of the REPL
    to a phrase).

    A phrase with several readings of different meaning is shown with all its readings and
    counts as rejected, since no single vector can be handed on.
    """
    reading, text, accepted = answer_reading(
        grammar,
        phrase,
        as_json=as_json,
        show_derivation=show_derivation,
        previous=previous,
        context_when_used=context_when_used,
    )
    return text, accepted


def answer_reading(
    grammar,
    phrase: str,
    *,
    as_json: bool,
    show_derivation: bool = True,
    previous=None,
    context_when_used: bool = False,
):
    """:func:`answer_phrase`, with the reading (``None`` when the phrase was refused)."""
    try:
        readings = grammar.parse_all(phrase, previous)
        if len(readings) > 1:
            raise AmbiguousPhraseError(
                f"{len(readings)} readings with different meanings", phrase, 1, readings
            )
        reading = readings[0] if readings else grammar.parse(phrase, previous)
    except AmbiguousPhraseError as error:
        if as_json:
            answer = json.dumps(ambiguity_to_json(grammar, phrase, error), ensure_ascii=False)
            return None, answer, False
        return (
            None,
            format_ambiguity(grammar, phrase, error, show_derivation=show_derivation),
            False,
        )
    except AdverbError as error:
        if as_json:
            return None, json.dumps(error_to_json(phrase, error), ensure_ascii=False), False
        return None, format_error(phrase, error), False
    if as_json:
        return (
            reading,
            json.dumps(reading_to_json(grammar, phrase, reading), ensure_ascii=False),
            True,
        )
    return reading, format_reading(grammar, phrase, reading, show_derivation=show_derivation), True


# Grammars -----------------------------------------------------------------------------------


def format_grammar_line(grammar) -> str:
    axes = ", ".join(
        f"{axis} ({grammar.poles[axis][0]}/{grammar.poles[axis][1]})" for axis in grammar.axes
    )
    return f"grammar {grammar.name}: axes {axes}"


def grammar_to_json(grammar) -> dict:
    return {
        "name": grammar.name,
        "axes": list(grammar.axes),
        "poles": {axis: list(grammar.poles[axis]) for axis in grammar.axes},
        "verbs": list(grammar.verbs),
    }


def format_grammar_list(grammars: Sequence) -> str:
    lines = []
    for grammar in grammars:
        lines.append(grammar.name)
        axes = ", ".join(
            f"{axis} (+{grammar.poles[axis][0]} / -{grammar.poles[axis][1]})"
            for axis in grammar.axes
        )
        lines.append(f"  axes:  {axes}")
        lines.append(f"  verbs: {', '.join(grammar.verbs) if grammar.verbs else '(none)'}")
    return "\n".join(lines)


def format_axes(grammar) -> str:
    rows = [("#", "axis", "positive", "negative")]
    for number, axis in enumerate(grammar.axes, 1):
        positive, negative = grammar.poles[axis]
        rows.append((str(number), axis, f"+ {positive}", f"- {negative}"))
    return f"axes of {grammar.name}, in vector order:\n" + _indent(_table(rows, align="><<<"))


def source_text(source) -> str:
    """``file:line`` of an entry, the file relative to the working folder when inside it."""
    path, line = source
    relative = os.path.relpath(path) if os.path.isabs(path) else path
    shown = path if relative.startswith("..") else relative
    return f"{shown}:{line}"


def format_lexicon(grammar, only: str | None = None) -> str:
    """Every entry (or those whose words contain ``only``): words, category, meaning, source."""
    rows = [("words", "category", "meaning", "source")]
    needle = only.lower() if only else None
    for entry in grammar.lexicon:
        text = " ".join(entry.words).replace(" ,", ",")
        if needle and needle not in text.lower():
            continue
        meaning = describe_meaning(entry.meaning, grammar.axes, grammar.poles)
        rows.append((text, str(entry.category), meaning, source_text(entry.source)))
    if len(rows) == 1:
        return f"no lexicon entry contains {only!r}"
    return _table(rows, align="<<<<")


def load_with_extras(load_grammar, spec: str, extras: Sequence[str]):
    """``load_grammar(spec)``, with extra axis files when there are any."""
    if extras:
        return load_grammar(spec, extra=list(extras))
    return load_grammar(spec)


# Layout -------------------------------------------------------------------------------------


def _table(rows, align: str) -> str:
    widths = [max(len(row[i]) for row in rows) for i in range(len(rows[0]))]
    lines = []
    for row in rows:
        cells = [
            cell.rjust(width) if how == ">" else cell.ljust(width)
            for cell, width, how in zip(row, widths, align)
        ]
        lines.append("  ".join(cells).rstrip())
    return "\n".join(lines)


def _indent(text: str, by: str = "  ") -> str:
    return "\n".join(by + line if line else line for line in text.split("\n"))
