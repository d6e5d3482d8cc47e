"""Finding grammar files (shipped ones by name, others by path) and reading them with their
includes.

Includes are followed with an explicit stack, never by recursion, and at most
:data:`MAX_INCLUDE_DEPTH` deep, so a chain of a thousand files is refused at the include that
goes too deep (with its file, line and column) rather than exhausting Python's stack.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path

from adverbs.errors import GrammarFileError
from adverbs.grammar.files import Statement, read_grammar_file

GRAMMAR_SUFFIX = ".ccg"
"""The suffix of a grammar file; a shipped grammar's name is its file's name without it."""
CORE_NAME = "core"
"""The shipped grammar every skill grammar includes: degree words, joining words, fillers."""
MAX_INCLUDE_DEPTH = 32
"""Includes followed at most, one inside the other."""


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


def _included(statement: Statement, path: Path, depth: int) -> Path:
    if depth >= MAX_INCLUDE_DEPTH:
        raise GrammarFileError(
            f"includes nest more than {MAX_INCLUDE_DEPTH} files deep",
            statement.path,
            statement.line,
            statement.column,
            (f"at most {MAX_INCLUDE_DEPTH} nested includes",),
        )
    try:
        return resolve(statement.values[0], path)
    except FileNotFoundError:
        raise GrammarFileError(
            f"no grammar file named {statement.values[0]!r} (neither shipped nor beside this file)",
            statement.path,
            statement.line,
            statement.column,
            ("a shipped grammar name or a path",),
        ) from None


def read_statements(paths) -> tuple[list[Statement], list[str]]:
    """The statements of ``paths`` and everything they include, each file once, an included
    file's statements before those of the file that includes it; and the files in that order."""
    statements: list[Statement] = []
    order: list[str] = []
    seen: set[str] = set()
    for first in paths:
        first = Path(first)
        if str(first.resolve()) in seen:
            continue
        seen.add(str(first.resolve()))
        # Each frame: a file, its statements, and the index of the next statement to look at.
        stack = [(first, read_grammar_file(first), [0])]
        while stack:
            path, own, index = stack[-1]
            if index[0] < len(own):
                statement = own[index[0]]
                index[0] += 1
                if statement.kind == "include":
                    included = _included(statement, path, len(stack))
                    key = str(included.resolve())
                    if key not in seen:
                        seen.add(key)
                        stack.append((included, read_grammar_file(included), [0]))
                continue
            stack.pop()
            order.append(str(path))
            statements.extend(statement for statement in own if statement.kind != "include")
    return statements, order
