"""A reading of a phrase, and the phrase said after another (:class:`Utterance`)."""

from __future__ import annotations

from fractions import Fraction

import numpy as np

from adverbs.errors import PhraseError, PreviousPhraseError
from adverbs.language.derivation import Derivation, describe_meaning
from adverbs.language.semantics import SCALE_OF_MAXIMUM, Shift, normalize

__all__ = ["PhraseTypeError", "Reading", "Utterance", "previous_reading", "vector_of"]


class PhraseTypeError(PhraseError):
    """A phrase (or a previous correction) that is not text at all."""


class Utterance(str):
    """A phrase said after an earlier correction: the text, and ``previous``, what it was said
    after (a :class:`Reading`, a phrase, another utterance, or ``None``).

    :meth:`~adverbs.parsing.parser.Grammar.parse` reads an utterance in the context of its
    ``previous`` when no other is given, so a search told an utterance reads "once more" or
    "half way back" against the last correction without knowing of it. An utterance is text: it
    prints, compares and serialises as its phrase.
    """

    previous: object
    _reading: Reading | None = None

    def __new__(cls, text: str, previous=None):
        said = super().__new__(cls, text)
        said.previous = previous
        return said

    def __repr__(self) -> str:
        return f"Utterance({str(self)!r}, previous={self.previous!r})"

    def __reduce__(self):
        return (Utterance, (str(self), self.previous))


class Reading:
    """One reading of a phrase: exact raw vector, normalised vector, amounts, meaning and
    derivation; ``previous`` is the reading of the correction it was said after (``None``),
    and ``used_context`` says whether its meaning refers to it."""

    __slots__ = ("grammar", "phrase", "shift", "previous", "used_context", "_raw", "_derivation")

    def __init__(
        self, grammar, phrase: str, shift: Shift, previous=None, used_context: bool = False
    ):
        self.grammar = grammar
        self.phrase = phrase
        self.shift = shift
        self.previous = previous
        self.used_context = used_context
        self._raw: tuple[Fraction, ...] | None = None
        self._derivation: Derivation | None = None

    @property
    def raw(self) -> tuple[Fraction, ...]:
        raw = self._raw
        if raw is None:
            raw = self._raw = self.shift.raw
        return raw

    @property
    def normalized(self) -> tuple[Fraction, ...]:
        return normalize(self.raw)

    @property
    def vector(self) -> np.ndarray:
        return vector_of(self.shift)

    @property
    def amounts(self) -> tuple[Fraction | None, ...]:
        """Per axis, the change along its positive direction in its unit, as the phrase
        measures it ("4 cm to the left": -1/25 on an axis in metres); ``None`` where the phrase
        gives no quantity."""
        amounts = self.shift.amounts
        return tuple(amounts) if amounts is not None else (None,) * len(self.shift.numerators)

    @property
    def units(self) -> tuple[str | None, ...]:
        """The unit of each axis's amounts (``None`` for an axis measured in none)."""
        return tuple(m.unit if m is not None else None for m in self.grammar.measures)

    @property
    def meaning(self) -> str:
        return describe_meaning(
            self.shift, self.grammar.axes, self.grammar.poles, self.grammar.measures
        )

    @property
    def derivation(self) -> Derivation:
        derivation = self._derivation
        if derivation is None:
            derivation = self.grammar.derive(self.phrase, previous=self.previous)
            self._derivation = derivation
        return derivation

    def to_json(self) -> dict:
        return {
            "phrase": self.phrase,
            "axes": list(self.grammar.axes),
            "raw": [str(value) for value in self.raw],
            "normalized": [str(value) for value in self.normalized],
            "vector": [float(value) for value in self.vector],
            "amounts": [None if a is None else str(a) for a in self.amounts],
            "meaning": self.meaning,
            "used_context": self.used_context,
            "derivation": self.derivation.to_json(),
        }

    def __repr__(self) -> str:
        return f"Reading({self.phrase!r}, meaning={self.meaning!r})"


def vector_of(shift: Shift) -> np.ndarray:
    """The normalised vector of a displacement, as float64 (clipped to [-1, 1])."""
    scale = SCALE_OF_MAXIMUM * shift.denominator
    return np.array(
        [-1.0 if n <= -scale else 1.0 if n >= scale else n / scale for n in shift.numerators],
        dtype=np.float64,
    )


def previous_reading(grammar, text, previous=None) -> Reading | None:
    """The reading of the correction ``text`` is said after: ``previous`` (a Reading of
    ``grammar``'s axes, or a phrase parsed first), else the ``previous`` an
    :class:`Utterance` carries, else ``None``."""
    if previous is None:
        previous = getattr(text, "previous", None)
    if previous is None or isinstance(previous, Reading):
        if previous is not None and tuple(previous.grammar.axes) != tuple(grammar.axes):
            raise PreviousPhraseError(
                f"the previous correction was read over the axes "
                f"{', '.join(previous.grammar.axes)}; this grammar has {', '.join(grammar.axes)}",
                previous.phrase,
                1,
            )
        return previous
    if not isinstance(previous, str):
        raise PhraseTypeError(
            f"the previous correction must be a Reading or a phrase, not {type(previous).__name__}",
            "",
            1,
        )
    cached = getattr(previous, "_reading", None)
    if cached is not None and cached.grammar is grammar:
        return cached
    try:
        reading = grammar.parse(previous)
    except PhraseError as error:
        raise PreviousPhraseError(
            f"the previous correction does not parse: {error.message}", error.phrase, error.column
        ) from None
    if isinstance(previous, Utterance):
        previous._reading = reading
    return reading
