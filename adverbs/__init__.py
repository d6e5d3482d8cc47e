r"""The adverb phrase toolkit: a CCG-style grammar of adverb phrases that correct a skill.

    >>> from adverbs import load_grammar
    >>> g = load_grammar("fetch-slide")
    >>> r = g.parse("A little higher and much more to the left")
    >>> r.raw, r.normalized
    ((Fraction(1, 1), Fraction(-3, 1)), (Fraction(1, 3), Fraction(-1, 1)))

The names below are stable.

``load_grammar(name_or_path, extra=())`` -> :class:`Grammar`
    A shipped grammar by name (``list_grammars()``) or a grammar file by path; ``extra`` are
    paths of further axis files read on top (their axes come after the grammar's own, so every
    old phrase keeps its vector on the old axes).
``list_grammars()`` -> list of str
    The shipped grammars' names.
:class:`Grammar`
    ``name``, ``axes``, ``poles``, ``verbs``, ``lexicon`` (entries with ``words``, ``category``,
    ``meaning``, ``source`` = (path, line), ``kind`` in adverb/degree/verb/conj/contrast/frame; a
    word list may have entries of several categories), ``fillers``,
    ``start_categories``, ``coordinable``, ``sources``, ``measures`` (each axis's unit and
    largest quantity); ``parse(text, previous=None)`` -> :class:`Reading` (``previous``: the
    correction said before, a Reading or a phrase, for "once more", "half way back", "a bit
    less"), ``parse_all(text)`` -> list of readings, ``embed(text)`` -> numpy vector,
    ``realise(raw)`` -> phrase, ``tokenize(text)`` -> tokens (``text``, ``column``,
    ``category``, ``entry``, ``kind``), ``derive(text)`` -> :class:`Derivation`.
:class:`Reading`
    ``raw``, ``normalized`` (tuples of Fraction), ``vector`` (numpy), ``amounts`` (per axis the
    measured change in its unit, or None), ``meaning`` (str), ``previous`` and ``used_context``,
    ``shift`` (the exact :class:`~adverbs.language.semantics.Shift`), ``derivation`` (``to_text()``,
    ``to_json()``), ``to_json()``.
:class:`Utterance`
    A phrase (a ``str``) said after another: ``Utterance(text, previous)``; ``parse`` reads it in
    the context of its ``previous``.
Errors: :class:`AdverbError` > :class:`PhraseError` (``phrase``, ``column``, ``message``) >
    EmptyPhraseError, UnknownWordError (``suggestions``), UnexpectedWordError (``expected``),
    IncompletePhraseError (``expected``), ForeignWordError, WrongSkillError,
    CancelledPhraseError, ContradictionError, AmbiguousPhraseError (``readings``),
    PhraseTooLongError, MissingContextError, QuantityError, PreviousPhraseError;
    :class:`GrammarFileError` (``path``, ``line``, ``column``, ``expected``).
``AdverbGrounding`` (imported on first use, as it brings scikit-learn)
    The adverb-skill grounding, a scikit-learn regressor; see :mod:`adverbs.grounding.estimator`.
``read_labels(path, grammar=None, task_space=None, all_records=False)`` (imported on first use)
    A label file's standing answers as a pandas DataFrame (the ``pandas`` extra); see
    :mod:`adverbs.skills.labels.frames`.
``__version__``
    The installed distribution's version (``"0+unknown"`` for a checkout never installed).
Categories and combinators: :mod:`adverbs.language.categories` (``Category.parse``, ``forward``,
    ``backward``, ``coordinate``) and :mod:`adverbs.language.semantics` (the same on (category,
    meaning) signs, and ``forward_application``, ``backward_application``, ``coordination``).
"""

from __future__ import annotations

from importlib.metadata import PackageNotFoundError
from importlib.metadata import version as _version

from adverbs.errors import (
    AdverbError,
    AmbiguousPhraseError,
    CancelledPhraseError,
    ContradictionError,
    EmptyPhraseError,
    ForeignWordError,
    GrammarFileError,
    IncompletePhraseError,
    MissingContextError,
    PhraseError,
    PhraseTooLongError,
    PreviousPhraseError,
    QuantityError,
    UnexpectedWordError,
    UnknownWordError,
    WrongSkillError,
)
from adverbs.grammar.includes import resolve, shipped_names
from adverbs.grammar.lexicon import Entry, assemble
from adverbs.language.categories import Atom, Category, Functor
from adverbs.language.derivation import Derivation
from adverbs.parsing.parser import Grammar, Reading, RealiseError, Token, Utterance

__all__ = [
    "load_grammar",
    "list_grammars",
    "Grammar",
    "Reading",
    "Utterance",
    "Derivation",
    "Entry",
    "Token",
    "Category",
    "Atom",
    "Functor",
    "AdverbError",
    "PhraseError",
    "EmptyPhraseError",
    "UnknownWordError",
    "UnexpectedWordError",
    "IncompletePhraseError",
    "ForeignWordError",
    "WrongSkillError",
    "CancelledPhraseError",
    "ContradictionError",
    "AmbiguousPhraseError",
    "PhraseTooLongError",
    "MissingContextError",
    "QuantityError",
    "PreviousPhraseError",
    "GrammarFileError",
    "RealiseError",
    "AdverbGrounding",
    "read_labels",
]

try:
    __version__ = _version("adverbs")
except PackageNotFoundError:  # a checkout on the path that was never installed
    __version__ = "0+unknown"


def __getattr__(name: str):
    # The grounding brings scikit-learn (about 0.6 s to import), which parsing never needs.
    if name == "AdverbGrounding":
        from adverbs.grounding.estimator import AdverbGrounding

        return AdverbGrounding
    # Label files are the skills' data; their reader lives with them, above the language.
    if name == "read_labels":
        from adverbs.skills.labels.frames import read_labels

        return read_labels
    raise AttributeError(f"module 'adverbs' has no attribute {name!r}")


def list_grammars() -> list[str]:
    """The names of the shipped skill grammars."""
    return shipped_names()


def load_grammar(name_or_path, extra=()) -> Grammar:
    """Load a shipped grammar by name or a grammar file by path, with optional extra axis files.

    Raises
    ------
    GrammarFileError
        For a missing or malformed file, or a lexicon that is conflicting or ambiguous.
    """
    try:
        main = resolve(name_or_path)
    except FileNotFoundError:
        shipped = ", ".join(list_grammars())
        raise GrammarFileError(
            f"no shipped grammar or file named {str(name_or_path)!r} (shipped: {shipped})",
            str(name_or_path),
        ) from None
    paths = [main]
    for path in extra:
        try:
            paths.append(resolve(path))
        except FileNotFoundError:
            raise GrammarFileError(f"no grammar file {str(path)!r}", str(path)) from None
    loaded = {str(p.resolve()) for p in paths}
    foreign = []
    for name in list_grammars():
        candidate = resolve(name)
        if str(candidate.resolve()) not in loaded:
            foreign.append(candidate)
    return Grammar(assemble(paths, foreign))
