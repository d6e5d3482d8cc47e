"""What a line typed by a person means: a phrase through the grammar, or a session word.

Session words are matched whole, ignoring case, surrounding spaces and trailing punctuation:

- ``good`` (also ``done``): the execution is what the person wants (``adverbs teach``);
- ``same``, or an empty line: no difference worth a word (``adverbs label``);
- ``undo``: take back the last answer (``adverbs label``);
- ``quit`` (also ``exit``): end the session now; everything said so far is kept;
- ``help`` (also ``?``): show the words again.

Any other line is a phrase and goes through the grammar; a phrase the grammar rejects comes back
with the parser's message and a caret under the column it is about.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from typing import Any

from adverbs import AdverbError, PhraseError, RealiseError

SESSION_WORDS = {
    "good": "good",
    "done": "good",
    "same": "same",
    "": "same",
    "undo": "undo",
    "quit": "quit",
    "exit": "quit",
    "help": "help",
    "?": "help",
}


@dataclass(frozen=True)
class Answer:
    """A line read from a person.

    ``kind`` is ``"phrase"`` (``reading`` set), ``"rejected"`` (``error`` set) or one of the
    session words ``"good"``, ``"same"``, ``"undo"``, ``"quit"``, ``"help"``.
    """

    kind: str
    text: str
    reading: Any = None
    error: AdverbError | None = None


def session_word(text: str) -> str | None:
    """The session word ``text`` stands for, or ``None`` when it is meant as a phrase."""
    key = text.strip().lower()
    if key != "?":
        key = key.rstrip(".!").strip()
    return SESSION_WORDS.get(key)


def interpret(text: str, grammar) -> Answer:
    """Read ``text`` as a session word or a phrase of ``grammar``."""
    word = session_word(text)
    if word is not None:
        return Answer(word, text)
    try:
        reading = grammar.parse(text)
    except AdverbError as error:
        return Answer("rejected", text, error=error)
    return Answer("phrase", text, reading=reading)


def explain(text: str, error: AdverbError, indent: str = "  ") -> str:
    """The parser's message for a rejected phrase, with a caret under the column."""
    from adverbs.console.printing import format_error

    return "\n".join(indent + line for line in format_error(text, error).split("\n"))


def error_record(error: AdverbError) -> dict[str, Any]:
    """A rejected phrase's error as JSON: its kind, message and column."""
    record: dict[str, Any] = {
        "kind": type(error).__name__,
        "message": getattr(error, "message", str(error)),
    }
    if isinstance(error, PhraseError):
        record["column"] = error.column
    return record


def reading_record(reading) -> dict[str, Any]:
    """An accepted phrase as JSON: its meaning, the exact raw vector, the normalised one, and
    the amounts a quantity measured (only when it gives one)."""
    record: dict[str, Any] = {
        "meaning": str(reading.meaning),
        "raw": [str(Fraction(v)) for v in reading.raw],
        "vector": [float(v) for v in reading.vector],
    }
    amounts = getattr(reading, "amounts", ())
    if any(a is not None for a in amounts):
        record["amounts"] = [None if a is None else str(Fraction(a)) for a in amounts]
    return record


def example_phrases(grammar) -> list[str]:
    """Two phrases of ``grammar`` to show a person what can be said."""
    examples = []
    n = len(grammar.axes)
    for raw in ([1] + [3] * (n - 1), [-2] + [0] * (n - 1)):
        try:
            examples.append(grammar.realise(raw))
        except RealiseError:
            # A grammar without a word for that degree (no "a little", say) has no such
            # example; the help goes on without it.
            continue
    return examples


def vocabulary(grammar) -> list[str]:
    """The words Tab completes: the pole words, the degree words and the session words."""
    words = {"a", "little", "much", "and", "more", "good", "same", "undo", "quit", "help"}
    for positive, negative in grammar.poles.values():
        words.update(positive.lower().split())
        words.update(negative.lower().split())
    return sorted(words)
