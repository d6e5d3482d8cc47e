r"""Meanings in exact arithmetic and one semantic function per combinator.

Meanings (frozen values; the ``meaning`` of a lexicon entry is one of them):

:class:`Shift`  (adverb categories ``S\S``, any feature)
    An adverb denotes a function from skills to skills; it is represented by the displacement it
    adds over the grammar's axes, on the paper's scale (a bare adverb is 2). The numbers are kept
    as integers over one common denominator, so that sums and products stay exact and cheap;
    :attr:`Shift.raw` gives them as ``fractions.Fraction``. A description ("too fast") denotes
    the displacement that fixes what it describes.
:class:`Scale`  (``(S\S)/(S\S)`` and the other functors between adverb categories)
    A degree word, comparative or flip: a multiple of the identity ("a little" = 1/2, "much" =
    3/2, "more" = 1, "too" and "less" = -1). A functor over degree words ("very") scales the
    degree word it takes.
:class:`Skill`  (category ``S``)
    A skill, named by a verb (or ``None`` for the skill being corrected), with the displacement
    applied to it so far.
:class:`Restatement`  (``(S\S)[dmix]``)
    Descriptions followed by commands that say how to fix them ("too fast, slow down a bit").
:class:`Word`  (``conj``, ``contrast``, ``frame``)
    A word that joins or frames; it denotes nothing of its own.

Semantic functions, one per combinator (see :mod:`adverbs.language.combinators`): forward and
backward application (``fn(arg)``), :func:`coordination` (the sum, or a restatement),
:func:`contrast` ("higher, not lower" is "higher"), :func:`framing` (a frame adds nothing). A
function that finds the meanings at odds raises :class:`MeaningError`, naming the child it blames.

:func:`root_shift` turns the meaning of a complete phrase into its displacement, and
:func:`normalize` is applied to that displacement only, at the root: normalising is not
compositional (clipping a sum differs from summing clipped parts).
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from math import gcd

from adverbs.language import categories

SCALE_OF_MAXIMUM = 3


class MeaningError(Exception):
    """Meanings that do not go together; ``child`` is the index of the child to blame."""

    def __init__(self, message: str, child: int):
        super().__init__(message)
        self.message, self.child = message, child
        self.column: int | None = None  # set by the parser, which knows where the child is


@dataclass(frozen=True, slots=True)
class Shift:
    """A displacement ``numerators / denominator`` over the grammar's axes."""

    numerators: tuple[int, ...]
    denominator: int = 1

    @staticmethod
    def from_fractions(values) -> Shift:
        """The shift of these exact values, over their least common denominator."""
        values = [Fraction(value) for value in values]
        denominator = 1
        for value in values:
            denominator = denominator * value.denominator // gcd(denominator, value.denominator)
        return Shift(tuple(int(value * denominator) for value in values), denominator)

    @property
    def raw(self) -> tuple[Fraction, ...]:
        """The displacement on each axis, as exact fractions."""
        return tuple(Fraction(n, self.denominator) for n in self.numerators)

    @property
    def is_zero(self) -> bool:
        """Whether the shift moves along no axis."""
        return not any(self.numerators)

    def __add__(self, other: Shift) -> Shift:
        if self.denominator == other.denominator:
            return Shift(
                tuple(a + b for a, b in zip(self.numerators, other.numerators)), self.denominator
            )
        d1, d2 = self.denominator, other.denominator
        return Shift(
            tuple(a * d2 + b * d1 for a, b in zip(self.numerators, other.numerators)), d1 * d2
        )

    def scaled(self, numerator: int, denominator: int) -> Shift:
        if denominator < 0:
            numerator, denominator = -numerator, -denominator
        return Shift(tuple(n * numerator for n in self.numerators), self.denominator * denominator)

    def apply(self, skill: Skill) -> Skill:
        """An adverb applied to a skill: the skill with this displacement added."""
        return Skill(skill.verb, self if skill.shift is None else skill.shift + self)

    def is_opposite_of(self, other: Shift) -> bool:
        """Whether ``other`` points exactly the other way (a negative multiple of this)."""
        if self.is_zero or other.is_zero:
            return False
        ratios = {
            Fraction(b, a) if a else None
            for a, b in zip(self.numerators, other.numerators)
            if a or b
        }
        if len(ratios) != 1:
            return False
        (ratio,) = ratios
        return ratio is not None and ratio < 0


@dataclass(frozen=True, slots=True)
class Scale:
    """A degree word: multiplies a displacement (or another degree word) by ``numerator /
    denominator``.
    """

    numerator: int
    denominator: int = 1

    @property
    def value(self) -> Fraction:
        return Fraction(self.numerator, self.denominator)

    def apply(self, meaning):
        if isinstance(meaning, Scale):
            value = self.value * meaning.value
            return Scale(value.numerator, value.denominator)
        return meaning.scaled(self.numerator, self.denominator)


@dataclass(frozen=True, slots=True)
class Skill:
    """A skill named by ``verb`` with the displacement ``shift`` applied (``None``: none yet)."""

    verb: str | None
    shift: Shift | None = None


@dataclass(frozen=True, slots=True)
class Word:
    """A coordinator, contrast word or frame: it denotes nothing of its own."""

    word: str = "and"

    def apply(self, other):
        """ "but" before "not": the contrast word it introduces."""
        return other


Coordinator = Word


@dataclass(frozen=True, slots=True)
class Restatement:
    """Descriptions and the commands after them; on an axis both name the command wins."""

    described: Shift
    commanded: Shift

    @property
    def shift(self) -> Shift:
        values = [c if c else d for d, c in zip(self.described.raw, self.commanded.raw)]
        return Shift.from_fractions(values)


def check_restatement(described: Shift, command: Shift) -> None:
    """A command after a description must not contradict it on an axis both name."""
    for d, c in zip(described.numerators, command.numerators):
        if d and c and (d > 0) != (c > 0):
            raise MeaningError(
                "this contradicts the description before it (a description names what "
                "went wrong, so its fix and the command must point the same way)",
                2,
            )


def forward_application(fn, arg):
    """``>``: the functor on the left applied to its argument on the right."""
    return fn.apply(arg)


def backward_application(arg, fn):
    """``<``: the functor on the right applied to its argument on the left."""
    return fn.apply(arg)


def coordination(left, right, mixed: bool = False):
    """``<Φ>``: coordinated adverbs add their displacements; commands after descriptions
    (``mixed``) restate them."""
    if not mixed:
        return left + right
    if isinstance(left, Restatement):
        check_restatement(left.described, right)
        return Restatement(left.described, left.commanded + right)
    check_restatement(left, right)
    return Restatement(left, right)


def contrast(left: Shift, right: Shift) -> Shift:
    """``<¬>``: "X, not Y" is X when Y points exactly the other way."""
    if not left.is_opposite_of(right):
        raise MeaningError(
            "'X, not Y' needs Y to be the opposite of X (as in 'higher, not lower'); "
            "say only which way to go",
            2,
        )
    return left


def framing(frame, described):
    """``<F>``: a frame ("it was") adds nothing to what it introduces."""
    return described


def forward(left, right):
    """Forward application on signs ``(category, meaning)``."""
    category = categories.forward(left[0], right[0])
    return None if category is None else (category, forward_application(left[1], right[1]))


def backward(left, right):
    """Backward application on signs ``(category, meaning)``."""
    category = categories.backward(left[0], right[0])
    return None if category is None else (category, backward_application(left[1], right[1]))


def coordinate(left, conj, right, coordinable):
    """Coordination on signs: ``left`` and ``right`` joined by the coordinator sign ``conj``."""
    if conj[0] != categories.CONJ:
        return None
    category = categories.coordinate(left[0], right[0], coordinable)
    if category is None:
        return None
    return category, coordination(left[1], right[1], category.feature == categories.MIXED)


def root_shift(meaning) -> Shift | None:
    """The displacement a complete phrase denotes (``None`` for a bare verb)."""
    if isinstance(meaning, Skill):
        return meaning.shift
    if isinstance(meaning, Restatement):
        return meaning.shift
    return meaning


def normalize(raw) -> tuple[Fraction, ...]:
    """Raw values divided by 3 and clipped to [-1, 1], per axis (only ever at the root)."""
    return tuple(
        max(Fraction(-1), min(Fraction(1), Fraction(value) / SCALE_OF_MAXIMUM)) for value in raw
    )
