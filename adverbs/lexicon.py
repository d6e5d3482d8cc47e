r"""Assembling one skill's lexicon from grammar files: the shared core, the skill's axes, extras.

A skill file says ``include core``; extra axis files (a new axis such as softer-harder) are read
after it and add their axes after the skill's own, so every old phrase keeps its vector on the
old axes. Faults that concern several entries are refused here with the entries named: two
entries for the same words, an entry whose meaning does not fit its category, a pole word that
is not an adverb of its axis, and a multiword entry whose words also read as a sequence of other
entries that combine (the longest match would hide a reading).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction
from importlib import resources
from pathlib import Path

from adverbs.categories import BACKWARD, CONJ, Atom, Category, Functor, S, backward, forward
from adverbs.errors import GrammarFileError
from adverbs.grammar_files import Statement, read_grammar_file
from adverbs.semantics import Coordinator, Scale, Shift, Skill

GRAMMAR_SUFFIX = ".ccg"
CORE_NAME = "core"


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

    @property
    def verbs(self) -> tuple[str, ...]:
        return tuple(entry.text for entry in self.entries if entry.kind == "verb")


def shipped_directory():
    """The folder of the shipped grammar files.

    Installed, they are the package ``adverbs.grammars``; in a checkout imported without an
    install (``python -m adverbs`` from the repository) they are the top-level ``grammars/``
    folder beside ``adverbs/``, which is what the package is built from.
    """
    try:
        return resources.files("adverbs.grammars")
    except ModuleNotFoundError:
        return Path(__file__).resolve().parent.parent / "grammars"


def shipped_names() -> list[str]:
    """Names of the shipped skill grammars (the core is not a grammar of its own)."""
    names = []
    for item in shipped_directory().iterdir():
        if item.name.endswith(GRAMMAR_SUFFIX) and item.name != CORE_NAME + GRAMMAR_SUFFIX:
            names.append(item.name[: -len(GRAMMAR_SUFFIX)])
    return sorted(names)


def resolve(name_or_path, relative_to: Path | None = None) -> Path:
    """A shipped grammar's file by name, or a path (relative to ``relative_to`` if given)."""
    text = str(name_or_path)
    candidate = Path(text)
    if relative_to is not None and not candidate.is_absolute():
        beside = relative_to.parent / candidate
        for option in (beside, beside.with_name(beside.name + GRAMMAR_SUFFIX)):
            if option.is_file():
                return option
    # A bare name (no folder, no suffix) is a shipped grammar's name first, so that a stray
    # file called "ball-throw" in the working directory cannot stand in for the shipped one.
    if "/" not in text and "\\" not in text and not text.endswith(GRAMMAR_SUFFIX):
        shipped = shipped_directory() / (text + GRAMMAR_SUFFIX)
        if shipped.is_file():
            return Path(str(shipped))
    if candidate.is_file():
        return candidate
    raise FileNotFoundError(text)


def _read_with_includes(path: Path, seen: set[str], out: list[Statement], order: list[str]) -> None:
    key = str(path.resolve())
    if key in seen:
        return
    seen.add(key)
    statements = read_grammar_file(path)
    for statement in statements:
        if statement.kind == "include":
            try:
                included = resolve(statement.values[0], path)
            except FileNotFoundError:
                raise GrammarFileError(
                    f"no grammar file named {statement.values[0]!r} (neither shipped nor beside this file)",
                    statement.path, statement.line, statement.column, ("a shipped grammar name or a path",),
                ) from None
            _read_with_includes(included, seen, out, order)
    order.append(str(path))
    out.extend(statement for statement in statements if statement.kind != "include")


def read_statements(paths) -> tuple[list[Statement], list[str]]:
    statements: list[Statement] = []
    order: list[str] = []
    seen: set[str] = set()
    for path in paths:
        _read_with_includes(Path(path), seen, statements, order)
    return statements, order


def _fault(statement: Statement, message: str, expected=()) -> GrammarFileError:
    return GrammarFileError(message, statement.path, statement.line, statement.column, expected)


def is_adverb_category(category: Category) -> bool:
    r"""Whether ``category`` is ``X\X`` for an atomic ``X`` without feature (a skill modifier)."""
    return (isinstance(category, Functor) and category.slash == BACKWARD and category.feature is None
            and isinstance(category.argument, Atom) and category.argument.feature is None
            and category.result == category.argument)


def _meaning(statement: Statement, category: Category, terms, axes: dict[str, int]):
    """The meaning an entry's terms denote, checked against its category."""
    path = statement.path
    heads = [name for name, _, _, _ in terms]
    if heads == ["verb"] and terms[0][1] is None:
        kind, meaning, fits = "verb", Skill(statement.values[0][0]), category == S
        want = "S"
    elif heads == ["conj"] and terms[0][1] is None:
        kind, meaning, fits = "conj", Coordinator(statement.values[0][0]), category == CONJ
        want = "conj"
    elif heads == ["scale"]:
        value = terms[0][1]
        if value is None or value <= 0:
            raise GrammarFileError("a scale needs a positive number such as 1/2", path, terms[0][2],
                                   terms[0][3], ("a positive number",))
        kind, meaning = "degree", Scale(value.numerator, value.denominator)
        fits = (isinstance(category, Functor) and category.result == category.argument
                and is_adverb_category(category.argument))
        want = r"(S\S)/(S\S) or (S\S)\(S\S)"
    else:
        values = [Fraction(0)] * len(axes)
        for name, number, line, column in terms:
            if name not in axes:
                known = ", ".join(list(axes) + ["scale", "verb", "conj"])
                raise GrammarFileError(f"unknown axis or meaning {name!r} (known: {known})", path, line, column,
                                       tuple(axes) + ("scale", "verb", "conj"))
            if number is None:
                raise GrammarFileError(f"axis {name!r} needs a signed amount such as +2", path, line,
                                       column + len(name), ("a number such as +2",))
            values[axes[name]] += number
        kind, meaning = "adverb", Shift.from_fractions(values)
        fits = is_adverb_category(category)
        want = r"S\S"
    if not fits:
        raise _fault(statement, f"a {kind} entry needs a category like {want}, not {category}", (want,))
    return kind, meaning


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
    name = None
    axes: dict[str, int] = {}
    poles: dict[str, tuple[str, str, Statement]] = {}
    start: list[Category] = []
    coordinable: list[Category] = []
    trailing: list[str] = []
    refused: dict[tuple[str, ...], str] = {}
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
                    raise _fault(statement, f"a start category must be a skill category such as S or an "
                                            f"adverb category such as S\\S, not {category}", ("S", "S\\S"))
            start.extend(c for c in statement.values if c not in start)
        elif statement.kind == "coordinate":
            for category in statement.values:
                if not is_adverb_category(category):
                    raise _fault(statement, f"coordination adds displacements, so it joins adverb categories "
                                            f"such as S\\S, not {category}", ("S\\S",))
            coordinable.extend(c for c in statement.values if c not in coordinable)
        elif statement.kind == "trailing":
            trailing.extend(t for t in statement.values if t not in trailing)
        elif statement.kind == "refuse":
            for phrase in statement.values[0]:
                refused[words_of(phrase)] = statement.values[1]
    if name is None:
        name = Path(paths[0]).name.removesuffix(GRAMMAR_SUFFIX)
    if not start:
        start = [S]

    entries: list[Entry] = []
    by_words: dict[tuple[str, ...], Entry] = {}
    for statement in statements:
        if statement.kind != "entry":
            continue
        phrases, category, terms = statement.values
        kind, meaning = _meaning(statement, category, terms, axes)
        for phrase in phrases:
            words = words_of(phrase)
            if not words:
                raise _fault(statement, f"the entry {phrase!r} holds no word")
            if kind == "verb":
                meaning_here = Skill(" ".join(words))
            else:
                meaning_here = meaning
            entry = Entry(words, category, meaning_here, (statement.path, statement.line), kind, statement.column)
            if words in by_words:
                other = by_words[words]
                raise _fault(statement, f"conflicting entries for {entry.text!r}: {other.describe()} "
                                        f"and {entry.describe()}")
            by_words[words] = entry
            entries.append(entry)

    for axis, (positive, negative, statement) in poles.items():
        for word, sign in ((positive, 1), (negative, -1)):
            entry = by_words.get(words_of(word))
            index = axes[axis]
            if entry is None or entry.kind != "adverb" or entry.meaning.numerators[index] * sign <= 0 or sum(
                    1 for n in entry.meaning.numerators if n) != 1:
                raise _fault(statement, f"pole word {word!r} of axis {axis!r} must be an adverb entry that moves "
                                        f"{'up' if sign > 0 else 'down'} that axis alone")

    for words in refused:
        if words in by_words:
            statement = next(s for s in statements if s.kind == "refuse" and words in map(words_of, s.values[0]))
            raise _fault(statement, f"{' '.join(words)!r} is both refused and a lexicon entry "
                                    f"({by_words[words].describe()})")
    _refuse_hidden_readings(entries, by_words, start, coordinable)
    foreign = _foreign_words(foreign_paths, by_words)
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
        refused=refused,
    )


def words_of(phrase: str) -> tuple[str, ...]:
    """The canonical words of a phrase: lower case, commas split off."""
    return tuple(phrase.lower().replace(",", " , ").split())


def _segmentations(words, by_words, start=0):
    if start == len(words):
        yield []
        return
    for end in range(start + 1, len(words) + 1):
        entry = by_words.get(words[start:end])
        if entry is not None:
            for rest in _segmentations(words, by_words, end):
                yield [entry] + rest


def _combines_to_one(cats) -> bool:
    """Whether a sequence of categories reduces to a single one by application (tiny CKY)."""
    n = len(cats)
    chart = {(i, i + 1): {cats[i]} for i in range(n)}
    for width in range(2, n + 1):
        for i in range(n - width + 1):
            cell = set()
            for k in range(i + 1, i + width):
                for a in chart[(i, k)]:
                    for b in chart[(k, i + width)]:
                        for result in (forward(a, b), backward(a, b)):
                            if result is not None:
                                cell.add(result)
            chart[(i, i + width)] = cell
    return bool(chart[(0, n)])


def _refuse_hidden_readings(entries, by_words, start, coordinable) -> None:
    for entry in entries:
        if len(entry.words) < 2:
            continue
        for parts in _segmentations(entry.words, by_words):
            if len(parts) > 1 and _combines_to_one([part.category for part in parts]):
                named = "; ".join(part.describe() for part in parts)
                raise GrammarFileError(
                    f"the multiword entry {entry.describe()} also reads as {named}: the lexicon is ambiguous",
                    entry.source[0], entry.source[1], entry.column,
                )


def _foreign_words(paths, own) -> dict[tuple[str, ...], tuple[str, str]]:
    """Adverbs and verbs of other skills: words -> (kind, skill name)."""
    foreign: dict[tuple[str, ...], tuple[str, str]] = {}
    for path in paths:
        try:
            statements, _ = read_statements([path])
        except GrammarFileError:
            continue
        skill = next((s.values[0] for s in statements if s.kind == "grammar" and s.values[0] != CORE_NAME),
                     Path(path).stem)
        for statement in statements:
            if statement.kind != "entry":
                continue
            terms = statement.values[2]
            heads = {t[0] for t in terms}
            if heads <= {"scale", "conj"}:
                continue
            kind = "verb" if heads == {"verb"} else "adverb"
            for phrase in statement.values[0]:
                words = words_of(phrase)
                if words and words not in own:
                    foreign.setdefault(words, (kind, skill))
    return foreign
