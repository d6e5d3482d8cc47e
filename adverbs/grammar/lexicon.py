r"""Assembling one skill's lexicon from grammar files: the shared core, the skill's axes, extras.

A skill file says ``include core``; extra axis files (a new axis such as softer-harder) are read
after it and add their axes after the skill's own, so every old phrase keeps its vector on the
old axes. A skill file extends a core word by giving it an entry of another category, and
replaces the core's entries for a word with ``override``. Faults that concern several entries are
refused here with the entries named: two entries for the same words and category, an entry
whose meaning does not fit its category, a pole word that is not an adverb of its axis, a
filler that is also an entry, and a multiword entry whose words also read as a sequence of
other entries that combine (:mod:`adverbs.grammar.overlaps`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from adverbs.errors import GrammarFileError
from adverbs.grammar.entry_meanings import entry_meaning, is_adverb_category, is_scale_category
from adverbs.grammar.files import Statement
from adverbs.grammar.foreign import foreign_words
from adverbs.grammar.includes import (
    CORE_NAME,
    GRAMMAR_SUFFIX,
    read_statements,
    resolve,
    shipped_directory,
    shipped_names,
)
from adverbs.grammar.overlaps import refuse_hidden_readings
from adverbs.grammar.units import UnitTable, unit_table
from adverbs.language.categories import ADVERB, Atom, Category, S
from adverbs.language.semantics import Skill

__all__ = [
    "is_adverb_category",
    "is_scale_category",
    "Entry",
    "Lexicon",
    "assemble",
    "resolve",
    "shipped_names",
    "shipped_directory",
    "words_of",
    "read_statements",
    "GRAMMAR_SUFFIX",
    "CORE_NAME",
]

MAX_ENTRY_WORDS = 16


@dataclass(frozen=True)
class Entry:
    """One lexicon entry: the words it covers, its category and meaning, where it was written."""

    words: tuple[str, ...]
    category: Category
    meaning: object
    source: tuple[str, int]
    kind: str
    column: int = 1

    @property
    def text(self) -> str:
        return " ".join(self.words).replace(" ,", ",")

    def describe(self) -> str:
        return f"{self.text!r} := {self.category} at {self.source[0]}:{self.source[1]}"


@dataclass
class Lexicon:
    """Everything a grammar's parser is built from."""

    name: str
    axes: tuple[str, ...]
    poles: dict[str, tuple[str, str]]
    entries: list[Entry]
    start: tuple[Category, ...]
    coordinable: tuple[Category, ...]
    trailing: tuple[str, ...]
    sources: tuple[str, ...]
    foreign: dict[tuple[str, ...], tuple[str, str]] = field(default_factory=dict)
    refused: dict[tuple[str, ...], str] = field(default_factory=dict)
    fillers: frozenset = frozenset()
    units: UnitTable = field(default_factory=UnitTable)

    @property
    def verbs(self) -> tuple[str, ...]:
        return tuple(entry.text for entry in self.entries if entry.kind == "verb")


def _fault(statement: Statement, message: str, expected=()) -> GrammarFileError:
    return GrammarFileError(message, statement.path, statement.line, statement.column, expected)


def _settings(statements, paths):
    """The grammar's name, axes, poles, roots, coordinable categories, trailing marks,
    refused words and fillers."""
    name = None
    axes: dict[str, int] = {}
    poles: dict[str, tuple[str, str, Statement]] = {}
    start: list[Category] = []
    coordinable: list[Category] = []
    trailing: list[str] = []
    refused: dict[tuple[str, ...], tuple[str, Statement]] = {}
    fillers: dict[tuple[str, ...], Statement] = {}
    for statement in statements:
        if statement.kind == "grammar":
            if statement.path == str(Path(paths[0])):
                name = statement.values[0]
        elif statement.kind == "axis":
            axis, positive, negative = statement.values
            if axis in axes:
                raise _fault(statement, f"axis {axis!r} is declared twice")
            axes[axis] = len(axes)
            poles[axis] = (positive.lower(), negative.lower(), statement)
        elif statement.kind == "start_categories":
            for category in statement.values:
                if not (isinstance(category, Atom) or is_adverb_category(category)):
                    raise _fault(
                        statement,
                        f"a start category must be a skill category such as S or an "
                        f"adverb category such as S\\S, not {category}",
                        ("S", "S\\S"),
                    )
            start.extend(c for c in statement.values if c not in start)
        elif statement.kind == "coordinate":
            for category in statement.values:
                if not is_adverb_category(category):
                    raise _fault(
                        statement,
                        f"coordination adds displacements, so it joins adverb categories "
                        f"such as S\\S, not {category}",
                        ("S\\S",),
                    )
            coordinable.extend(c for c in statement.values if c not in coordinable)
        elif statement.kind == "trailing":
            trailing.extend(t for t in statement.values if t not in trailing)
        elif statement.kind == "refuse":
            for phrase in statement.values[0]:
                refused[words_of(phrase)] = (statement.values[1], statement)
        elif statement.kind == "filler":
            for phrase in statement.values:
                fillers.setdefault(_checked_words(statement, phrase), statement)
    if name is None:
        name = Path(paths[0]).name.removesuffix(GRAMMAR_SUFFIX)
    return name, axes, poles, start or [S], coordinable, trailing, refused, fillers


def _checked_words(statement: Statement, phrase: str) -> tuple[str, ...]:
    words = words_of(phrase)
    if not words:
        raise _fault(statement, f"the entry {phrase!r} holds no word")
    if len(words) > MAX_ENTRY_WORDS:
        raise _fault(
            statement, f"the entry {phrase!r} holds {len(words)} words; at most {MAX_ENTRY_WORDS}"
        )
    return words


def _entries(statements, axes, fillers) -> tuple[list[Entry], dict]:
    """The lexicon entries in file order, after overrides, and the entries of each word list."""
    entries: list[Entry] = []
    by_words: dict[tuple[str, ...], list[Entry]] = {}
    for statement in statements:
        if statement.kind != "entry":
            continue
        phrases, category, terms, override = statement.values
        kind, meaning = entry_meaning(statement, category, terms, axes)
        for phrase in phrases:
            words = _checked_words(statement, phrase)
            here = Skill(" ".join(words)) if kind == "verb" else meaning
            entry = Entry(
                words, category, here, (statement.path, statement.line), kind, statement.column
            )
            if words in fillers:
                raise _fault(
                    statement,
                    f"{entry.text!r} is both a filler "
                    f"({fillers[words].path}:{fillers[words].line}) and an entry",
                )
            if override:
                if words not in by_words:
                    raise _fault(
                        statement, f"override: no earlier entry for {entry.text!r} to replace"
                    )
                if any(e.source[0] != statement.path for e in by_words[words]):
                    entries = [
                        e for e in entries if e.words != words or e.source[0] == statement.path
                    ]
                    by_words[words] = [e for e in by_words[words] if e.source[0] == statement.path]
            for other in by_words.get(words, ()):
                if other.category == category:
                    raise _fault(
                        statement,
                        f"conflicting entries for {entry.text!r}: {other.describe()} "
                        f"and {entry.describe()}",
                    )
            by_words.setdefault(words, []).append(entry)
            entries.append(entry)
    return entries, by_words


def _check_poles(poles, axes, by_words) -> None:
    for axis, (positive, negative, statement) in poles.items():
        for word, sign in ((positive, 1), (negative, -1)):
            index = axes[axis]
            adverbs = [e for e in by_words.get(words_of(word), ()) if e.category == ADVERB]
            entry = adverbs[0] if adverbs else None
            if (
                entry is None
                or entry.meaning.numerators[index] * sign <= 0
                or sum(1 for n in entry.meaning.numerators if n) != 1
            ):
                raise _fault(
                    statement,
                    f"pole word {word!r} of axis {axis!r} must be an adverb entry (S\\S) "
                    f"that moves {'up' if sign > 0 else 'down'} that axis alone",
                )


def assemble(paths, foreign_paths=()) -> Lexicon:
    """Read grammar files (with their includes) into one lexicon, refusing faulty ones.

    Parameters
    ----------
    paths : sequence of path
        The skill's file first, then extra axis files.
    foreign_paths : sequence of path
        Files of other skills: their adverbs and verbs are recognised to be refused with
        :class:`~adverbs.errors.ForeignWordError` and :class:`~adverbs.errors.WrongSkillError`.
    """
    statements, order = read_statements(paths)
    name, axes, poles, start, coordinable, trailing, refused, fillers = _settings(statements, paths)
    entries, by_words = _entries(statements, axes, fillers)
    _check_poles(poles, axes, by_words)
    for words, (_, statement) in refused.items():
        if words in fillers:
            raise _fault(statement, f"{' '.join(words)!r} is both refused and a filler")
    refuse_hidden_readings(by_words, tuple(coordinable))
    units = unit_table(statements, axes, set(by_words) | set(fillers))
    for words in units.words:
        refused.pop(words, None)
    # A word this grammar refuses keeps its own reason, even when another skill has it or a
    # phrase of another skill begins with it ("above" refused here, "above the target" elsewhere).
    foreign = {
        words: owner
        for words, owner in foreign_words(
            foreign_paths, set(by_words) | set(fillers) | set(units.words)
        ).items()
        if not any(words[:n] in refused for n in range(1, len(words) + 1))
    }
    return Lexicon(
        name=name,
        axes=tuple(axes),
        poles={axis: (p, n) for axis, (p, n, _) in poles.items()},
        entries=entries,
        start=tuple(start),
        coordinable=tuple(coordinable),
        trailing=tuple(trailing),
        sources=tuple(order),
        foreign=foreign,
        refused={words: reason for words, (reason, _) in refused.items()},
        fillers=frozenset(fillers),
        units=units,
    )


def words_of(phrase: str) -> tuple[str, ...]:
    """The canonical words of a phrase: lower case, commas split off."""
    return tuple(phrase.lower().replace(",", " , ").split())
