"""The toolkit's errors: one base, phrase errors that carry a column, grammar-file errors.

Every error a user can cause derives from :class:`AdverbError`; parsing and embedding never let
any other exception escape.
"""

from __future__ import annotations

import os


class AdverbError(Exception):
    """Base of every error of the toolkit."""


class PhraseError(AdverbError):
    """A phrase the grammar rejects.

    Attributes
    ----------
    phrase : str
        The input as given.
    column : int
        1-based column inside ``phrase`` of the word the error is about; for a phrase that stops
        too early, the column just after its last word (never beyond the last character); 1 for
        an empty phrase and for a phrase that cancels out.
    message : str
        What was wrong, in words.
    """

    def __init__(self, message: str, phrase: str = "", column: int = 1):
        self.message = message
        self.phrase = phrase
        self.column = column
        super().__init__(f"column {column}: {message}")


class EmptyPhraseError(PhraseError):
    """The phrase holds no word."""


class UnknownWordError(PhraseError):
    """A word no lexicon knows; ``suggestions`` are the nearest lexicon words."""

    def __init__(self, message: str, phrase: str = "", column: int = 1, suggestions=()):
        super().__init__(message, phrase, column)
        self.suggestions = tuple(suggestions)


class UnexpectedWordError(PhraseError):
    """A known word where the grammar allows none of its kind; ``expected`` lists what fits."""

    def __init__(self, message: str, phrase: str = "", column: int = 1, expected=()):
        super().__init__(message, phrase, column)
        self.expected = tuple(expected)


class IncompletePhraseError(PhraseError):
    """The phrase stops before it is complete ("a little", "higher and")."""

    def __init__(self, message: str, phrase: str = "", column: int = 1, expected=()):
        super().__init__(message, phrase, column)
        self.expected = tuple(expected)


class ForeignWordError(PhraseError):
    """An adverb of an axis this skill does not have ("to the left" on Ball-Throw)."""


class WrongSkillError(PhraseError):
    """A verb of another skill ("hit the puck" on Ball-Throw)."""


class CancelledPhraseError(PhraseError):
    """The phrase parses but its displacement is zero on every axis ("higher and lower")."""


class ContradictionError(PhraseError):
    """The phrase's parts contradict each other ("higher, not to the left"; "too fast, faster")."""


class MissingContextError(PhraseError):
    """The phrase refers to the last correction ("once more", "a bit less", "reverse that") and
    none was given."""


class QuantityError(PhraseError):
    """A quantity that does not fit its axis: a unit of another kind ("4 cm sooner"), zero, more
    than the axis's range, or a unit the grammar does not declare."""


class PreviousPhraseError(PhraseError):
    """The correction given as the context does not parse; ``phrase`` and ``column`` are its."""


class PhraseTooLongError(PhraseError):
    """The phrase is longer than any correction a person would give."""


class AmbiguousPhraseError(PhraseError):
    """The phrase has several readings with different meanings; ``readings`` holds them all.

    Grammars are refused at load time unless their categories give every phrase at most one
    derivation (see :mod:`adverbs.parsing.parser`), so shipped grammars never raise it.
    """

    def __init__(self, message: str, phrase: str = "", column: int = 1, readings=()):
        super().__init__(message, phrase, column)
        self.readings = list(readings)


class GrammarFileError(AdverbError):
    """A grammar file that cannot be read or assembled.

    Attributes
    ----------
    path : str
        The file.
    line, column : int
        1-based position of the fault (0 when it concerns the whole file).
    expected : tuple of str
        What could have come at that position, when that is known.
    """

    def __init__(self, message: str, path: str = "", line: int = 0, column: int = 0, expected=()):
        self.message = message
        self.path = str(path)
        self.line = line
        self.column = column
        self.expected = tuple(expected)
        where = self.path
        if line:
            where += f":{line}:{column}" if column else f":{line}"
        super().__init__(f"{where}: {message}" if where else message)


class CategorySyntaxError(AdverbError, ValueError):
    """A malformed category text; ``offset`` is the 0-based position inside it."""

    def __init__(self, message: str, offset: int = 0, expected: str = ""):
        super().__init__(message)
        self.message = message
        self.offset = offset
        self.expected = expected


class GroundingError(AdverbError, ValueError):
    """A grounding cannot be built, fitted, saved or loaded as asked (says what and where)."""


class ModelFileError(GroundingError):
    """A model file that cannot be loaded; ``path`` and, when known, the ``key`` (a JSON path
    such as ``training.pairs[3].tau``) or the 1-based ``line`` and ``column`` say where."""

    def __init__(
        self,
        path: str | os.PathLike[str],
        message: str,
        key: str | None = None,
        line: int | None = None,
        column: int | None = None,
    ):
        self.path = str(path)
        self.message = message
        self.key = key
        self.line = line
        self.column = column
        where = self.path if line is None else f"{self.path}:{line}:{column}"
        super().__init__(f"{where}: {key}: {message}" if key else f"{where}: {message}")
