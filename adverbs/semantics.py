r"""Meanings in exact arithmetic and one semantic function per combinator.

Meanings (frozen values; the ``meaning`` of a lexicon entry is one of them):

:class:`Shift`  (category ``S\S``)
    An adverb denotes a function from skills to skills; it is represented by the displacement it
    adds over the grammar's axes, on the paper's scale (a bare adverb is 2). The numbers are kept
    as integers over one common denominator, so that sums and products stay exact and cheap;
    :attr:`Shift.raw` gives them as ``fractions.Fraction``.
:class:`Scale`  (category ``(S\S)/(S\S)``)
    A degree word or comparative: a function from displacements to displacements, a multiple of
    the identity ("a little" = 1/2, "much" = 3/2, "more" = 1).
:class:`Skill`  (category ``S``)
    A skill, named by a verb (or ``None`` for the skill being corrected), with the displacement
    applied to it so far.
:class:`Coordinator`  (category ``conj``)

Semantic functions, one per combinator (``fn`` is the functor's meaning, ``arg`` its argument's):

``forward_application(fn, arg)``   ``>``   ``fn(arg)``
``backward_application(arg, fn)``  ``<``   ``fn(arg)``
``coordination(left, right)``      ``<Φ>`` the sum of two displacements

and their counterparts on signs, pairs ``(category, meaning)``, that a chart parser calls on two
neighbouring constituents; each returns the combined sign or ``None`` when the categories do not
combine by that rule::

    forward(left_sign, right_sign) -> sign | None
    backward(left_sign, right_sign) -> sign | None
    coordinate(left_sign, conj_sign, right_sign, coordinable) -> sign | None

:func:`root_shift` turns the meaning of a complete phrase (category S, S\S or (S\S)[conj]) into
its displacement, and :func:`normalize` is applied to that displacement only, at the root:
normalising is not compositional (clipping a sum differs from summing clipped parts).
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from math import gcd

from adverbs import categories

SCALE_OF_MAXIMUM = 3


@dataclass(frozen=True, slots=True)
class Shift:
    """A displacement ``numerators / denominator`` over the grammar's axes."""

    numerators: tuple[int, ...]
    denominator: int = 1

    @staticmethod
    def from_fractions(values) -> "Shift":
        values = [Fraction(value) for value in values]
        denominator = 1
        for value in values:
            denominator = denominator * value.denominator // gcd(denominator, value.denominator)
        return Shift(tuple(int(value * denominator) for value in values), denominator)

    @property
    def raw(self) -> tuple[Fraction, ...]:
        return tuple(Fraction(n, self.denominator) for n in self.numerators)

    @property
    def is_zero(self) -> bool:
        return not any(self.numerators)

    def __add__(self, other: "Shift") -> "Shift":
        if self.denominator == other.denominator:
            return Shift(tuple(a + b for a, b in zip(self.numerators, other.numerators)), self.denominator)
        d1, d2 = self.denominator, other.denominator
        return Shift(tuple(a * d2 + b * d1 for a, b in zip(self.numerators, other.numerators)), d1 * d2)

    def scaled(self, numerator: int, denominator: int) -> "Shift":
        return Shift(tuple(n * numerator for n in self.numerators), self.denominator * denominator)

    def apply(self, skill: "Skill") -> "Skill":
        """An adverb applied to a skill: the skill with this displacement added."""
        return Skill(skill.verb, self if skill.shift is None else skill.shift + self)


@dataclass(frozen=True, slots=True)
class Scale:
    """A degree word: multiplies a displacement by ``numerator / denominator``."""

    numerator: int
    denominator: int = 1

    @property
    def value(self) -> Fraction:
        return Fraction(self.numerator, self.denominator)

    def apply(self, shift: Shift) -> Shift:
        return shift.scaled(self.numerator, self.denominator)


@dataclass(frozen=True, slots=True)
class Skill:
    """A skill named by ``verb`` with the displacement ``shift`` applied (``None``: none yet)."""

    verb: str | None
    shift: Shift | None = None


@dataclass(frozen=True, slots=True)
class Coordinator:
    word: str = "and"


def forward_application(fn, arg):
    """``>``: the functor on the left applied to its argument on the right."""
    return fn.apply(arg)


def backward_application(arg, fn):
    """``<``: the functor on the right applied to its argument on the left."""
    return fn.apply(arg)


def coordination(left: Shift, right: Shift) -> Shift:
    """``<Φ>``: coordinated adverbs add their displacements."""
    return left + right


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
    return None if category is None else (category, coordination(left[1], right[1]))


def root_shift(meaning) -> Shift | None:
    """The displacement a complete phrase denotes (``None`` for a bare verb)."""
    return meaning.shift if isinstance(meaning, Skill) else meaning


def normalize(raw) -> tuple[Fraction, ...]:
    """Raw values divided by 3 and clipped to [-1, 1], per axis (only ever at the root)."""
    return tuple(max(Fraction(-1), min(Fraction(1), Fraction(value) / SCALE_OF_MAXIMUM)) for value in raw)
