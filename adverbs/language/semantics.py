r"""Meanings in exact arithmetic and one semantic function per combinator.

Meanings (frozen values; the ``meaning`` of a lexicon entry is one of them):

:class:`Shift`  (adverb categories ``S\S``, any feature)
    An adverb denotes a function from skills to skills; it is represented by the displacement it
    adds over the grammar's axes, on the paper's scale (a bare adverb is 2). The numbers are kept
    as integers over one common denominator, so that sums and products stay exact and cheap;
    :attr:`Shift.raw` gives them as ``fractions.Fraction``. A description ("too fast") denotes
    the displacement that fixes what it describes. A phrase that gives a quantity ("4 cm to the
    right") also carries the shift's ``amounts``: per axis, the measured change along the axis's
    positive direction in the axis's unit, ``None`` where the phrase gives none.
:class:`Scale`  (``(S\S)/(S\S)`` and the other functors between adverb categories)
    A degree word, comparative or flip: a multiple of the identity ("a little" = 1/2, "much" =
    3/2, "more" = 1, "too" and "less" = -1). A functor over degree words ("very") scales the
    degree word it takes. A comparative ("more", "further") is marked, which matters only when
    it compares with the last step (:mod:`adverbs.language.meanings`).
:class:`Skill`  (category ``S``)
    A skill, named by a verb (or ``None`` for the skill being corrected), with the displacement
    applied to it so far.
:class:`Restatement`  (``(S\S)[dmix]``)
    Descriptions followed by commands that say how to fix them ("too fast, slow down a bit").
:class:`Word`  (``conj``, ``contrast``, ``frame``, ``repair``)
    A word that joins, frames or repairs; it denotes nothing of its own. A coordinator that is
    punctuation (``,``) *restates* (see :func:`coordination`).

Quantities, references to the last step and negated commands are meanings of
:mod:`adverbs.language.meanings`.

Semantic functions, one per combinator (see :mod:`adverbs.language.combinators`): forward and
backward application (``fn(arg)``), :func:`coordination` (the sum, a restatement, or the last
word on an axis), :func:`contrast` ("higher, not lower" is "higher"), :func:`framing` (a frame
adds nothing). A function that finds the meanings at odds raises :class:`MeaningError`, naming
the child it blames.

:func:`root_shift` turns the meaning of a complete phrase into its displacement, and
:func:`normalize` is applied to that displacement only, at the root: normalising is not
compositional (clipping a sum differs from summing clipped parts).
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from math import gcd

SCALE_OF_MAXIMUM = 3
BARE = 2
"""A bare adverb's size on the paper's scale ("higher" is 2, "a little higher" 1)."""

#: The kinds of :class:`MeaningError`: parts at odds, a reference to the last step with none
#: given, a quantity that does not fit its axis.
CONTRADICTION, CONTEXT, QUANTITY = "contradiction", "context", "quantity"
FUNCTOR = -1
"""The ``child`` of a :class:`MeaningError` raised by a functor about itself (the combinator
puts in its own index)."""


class MeaningError(Exception):
    """Meanings that do not go together; ``child`` is the index of the child to blame.

    ``kind`` says what went wrong: ``CONTRADICTION`` (parts at odds), ``CONTEXT`` (a reference to
    the last step with none given) or ``QUANTITY`` (a quantity that does not fit its axis);
    ``column``, when set, is the exact column to point at.
    """

    def __init__(self, message: str, child: int, kind: str = CONTRADICTION, column=None):
        super().__init__(message)
        self.message, self.child, self.kind = message, child, kind
        # When the error names none, the derivation sets it: it knows where the child is.
        self.column: int | None = column


Amounts = tuple  # tuple[Fraction | None, ...]


@dataclass(frozen=True, slots=True)
class Shift:
    """A displacement ``numerators / denominator`` over the grammar's axes, and the measured
    ``amounts`` a quantity gave (``None``: the phrase gives no quantity at all)."""

    numerators: tuple[int, ...]
    denominator: int = 1
    amounts: Amounts | None = None

    @staticmethod
    def from_fractions(values, amounts=None) -> Shift:
        """The shift of these exact values, over their least common denominator (with these
        amounts)."""
        values = [Fraction(value) for value in values]
        denominator = 1
        for value in values:
            denominator = denominator * value.denominator // gcd(denominator, value.denominator)
        shift = Shift(tuple(int(value * denominator) for value in values), denominator)
        return shift if amounts is None else shift.with_amounts(amounts)

    @property
    def raw(self) -> tuple[Fraction, ...]:
        """The displacement on each axis, as exact fractions."""
        return tuple(Fraction(n, self.denominator) for n in self.numerators)

    @property
    def is_zero(self) -> bool:
        """Whether the shift moves along no axis."""
        return not any(self.numerators)

    @property
    def named(self) -> tuple[int, ...]:
        """The axes this displacement moves."""
        return tuple(axis for axis, n in enumerate(self.numerators) if n)

    def amount(self, axis: int) -> Fraction | None:
        return None if self.amounts is None else self.amounts[axis]

    def with_amounts(self, amounts) -> Shift:
        if amounts is not None:
            amounts = tuple(amounts)
            if all(a is None for a in amounts):
                amounts = None
        return Shift(self.numerators, self.denominator, amounts)

    def plain(self) -> Shift:
        """The displacement without amounts."""
        return self if self.amounts is None else Shift(self.numerators, self.denominator)

    def __add__(self, other: Shift) -> Shift:
        if self.denominator == other.denominator:
            total = Shift(
                tuple(a + b for a, b in zip(self.numerators, other.numerators)), self.denominator
            )
        else:
            d1, d2 = self.denominator, other.denominator
            total = Shift(
                tuple(a * d2 + b * d1 for a, b in zip(self.numerators, other.numerators)), d1 * d2
            )
        if self.amounts is None and other.amounts is None:
            return total
        return total.with_amounts(
            _sum(self.amount(i), other.amount(i)) for i in range(len(self.numerators))
        )

    def scaled(self, numerator: int, denominator: int) -> Shift:
        if denominator < 0:
            numerator, denominator = -numerator, -denominator
        shift = Shift(tuple(n * numerator for n in self.numerators), self.denominator * denominator)
        if self.amounts is None:
            return shift
        factor = Fraction(numerator, denominator)
        return shift.with_amounts(None if a is None else a * factor for a in self.amounts)

    def scale_by(self, scale: Scale) -> Shift:
        return self.scaled(scale.numerator, scale.denominator)

    def replaced_on(self, other: Shift, axes) -> Shift:
        """This displacement with ``other``'s values (and amounts) on ``axes``."""
        mine, theirs = self.raw, other.raw
        values = [theirs[i] if i in axes else mine[i] for i in range(len(mine))]
        amounts = [other.amount(i) if i in axes else self.amount(i) for i in range(len(mine))]
        return Shift.from_fractions(values, amounts)

    def apply(self, skill: Skill) -> Skill:
        """An adverb applied to a skill: the skill with this displacement added."""
        if skill.shift is None:
            return Skill(skill.verb, self)
        check_amounts(skill.shift, self, 1)
        return Skill(skill.verb, skill.shift + self)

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


def _sum(a, b):
    if a is None:
        return b
    return a if b is None else a + b


def check_amounts(left: Shift, right: Shift, child: int) -> None:
    """Refuse an axis given as a quantity on one side and as a degree only on the other."""
    if left.amounts is None and right.amounts is None:
        return
    for axis in range(len(left.numerators)):
        ours, theirs = left.amount(axis), right.amount(axis)
        if (ours is None) != (theirs is None) and left.numerators[axis] and right.numerators[axis]:
            raise MeaningError(
                "this names an axis the phrase gives as a quantity elsewhere; give it one way "
                "('4 cm to the right', or 'a bit more to the right')",
                child,
                QUANTITY,
            )


@dataclass(frozen=True, slots=True)
class Scale:
    """A degree word: multiplies a displacement (or another degree word) by ``numerator /
    denominator``; ``comparative`` marks "more", "further" and the like.
    """

    numerator: int
    denominator: int = 1
    comparative: bool = False

    @property
    def value(self) -> Fraction:
        return Fraction(self.numerator, self.denominator)

    def apply(self, meaning):
        if isinstance(meaning, Scale):
            value = self.value * meaning.value
            return Scale(value.numerator, value.denominator, meaning.comparative)
        return meaning.scale_by(self)


@dataclass(frozen=True, slots=True)
class Skill:
    """A skill named by ``verb`` with the displacement ``shift`` applied (``None``: none yet)."""

    verb: str | None
    shift: Shift | None = None


@dataclass(frozen=True, slots=True)
class Word:
    """A coordinator, contrast word, frame or repair marker: it denotes nothing of its own.
    A coordinator that ``restates`` (a comma) lets a conjunct that names an axis again in the
    same direction say the last word on it."""

    word: str = "and"
    restates: bool = False

    def apply(self, other):
        """ "but" before "not": the contrast word it introduces."""
        return other


Coordinator = Word


@dataclass(frozen=True)
class Restatement:
    """Descriptions and the commands after them; on an axis both name the command wins."""

    described: Shift
    commanded: Shift

    @property
    def shift(self) -> Shift:
        named = self.commanded.named
        return self.described.replaced_on(self.commanded, named)


@dataclass(frozen=True, slots=True)
class Repaired:
    """A repaired phrase: ``before`` with ``after`` on the axes ``after`` names. What is
    coordinated after the repair joins ``after``: the repair marker's scope runs to the end of
    the phrase ("up and right, I mean up and left" repairs with "up and left"), though the
    derivation attaches each later conjunct by itself."""

    before: Shift
    after: Shift

    @property
    def shift(self) -> Shift:
        return self.before.replaced_on(self.after, self.after.named)

    def apply(self, skill: Skill) -> Skill:
        return self.shift.apply(skill)


def check_restatement(described: Shift, command: Shift) -> None:
    """A command after a description must not contradict it on an axis both name."""
    for d, c in zip(described.numerators, command.numerators):
        if d and c and (d > 0) != (c > 0):
            raise MeaningError(
                "this contradicts the description before it (a description names what "
                "went wrong, so its fix and the command must point the same way)",
                2,
            )


def as_shift(meaning):
    """The displacement of an adverb meaning (a reference to the last step resolved)."""
    shift = getattr(meaning, "shift", None)
    if isinstance(meaning, Shift) or shift is None:
        return meaning
    return shift


def forward_application(fn, arg):
    """``>``: the functor on the left applied to its argument on the right."""
    return _applied(fn, arg, 0)


def backward_application(arg, fn):
    """``<``: the functor on the right applied to its argument on the left."""
    return _applied(fn, arg, 1)


def _applied(fn, arg, functor_child: int):
    try:
        return fn.apply(arg)
    except MeaningError as error:
        if error.child == FUNCTOR:
            error.child = functor_child
        elif error.child == -2:
            error.child = 1 - functor_child
        raise


def restates(left: Shift, right: Shift) -> tuple[int, ...]:
    """The axes ``right`` names again in the direction ``left`` gives them."""
    return tuple(
        axis
        for axis, (a, b) in enumerate(zip(left.numerators, right.numerators))
        if a and b and (a > 0) == (b > 0)
    )


def coordination(left, right, mixed: bool = False, restating: bool = False):
    """``<Φ>``: coordinated adverbs add their displacements; commands after descriptions
    (``mixed``) restate them; after a restating coordinator (a comma), a conjunct that names an
    axis again in the same direction says the last word on it ("lower, much lower")."""
    if isinstance(left, Repaired) and not mixed:
        return Repaired(left.before, coordination(left.after, right, False, restating))
    left, right = as_shift(left), as_shift(right)
    if not mixed:
        check_amounts(left, right, 2)
        if restating:
            again = restates(left, right)
            if again:
                others = tuple(a for a in right.named if a not in again)
                kept = left.replaced_on(right, again)
                rest = right.replaced_on(Shift((0,) * len(right.numerators)), again)
                return kept + rest if others else kept
        return left + right
    if isinstance(left, Restatement):
        check_restatement(left.described, right)
        return Restatement(left.described, left.commanded + right)
    check_restatement(left, right)
    return Restatement(left, right)


def contrast(left, right):
    """``<¬>``: "X, not Y" is X when Y points exactly the other way; "X, not D" (a degree word
    after the direction: "a bit higher, not a lot") is X."""
    left = as_shift(left)
    if isinstance(right, Scale) or getattr(right, "is_measure", False):
        return left
    if not left.is_opposite_of(as_shift(right)):
        raise MeaningError(
            "'X, not Y' needs Y to be the opposite of X (as in 'higher, not lower'); "
            "say only which way to go",
            2,
        )
    return left


def framing(frame, described):
    """``<F>``: a frame ("it was") adds nothing to what it introduces."""
    return as_shift(described)


def root_shift(meaning) -> Shift | None:
    """The displacement a complete phrase denotes (``None`` for a bare verb)."""
    if isinstance(meaning, Skill):
        return meaning.shift
    if isinstance(meaning, (Restatement, Repaired)):
        return meaning.shift
    return as_shift(meaning)


def normalize(raw) -> tuple[Fraction, ...]:
    """Raw values divided by 3 and clipped to [-1, 1], per axis (only ever at the root)."""
    return tuple(
        max(Fraction(-1), min(Fraction(1), Fraction(value) / SCALE_OF_MAXIMUM)) for value in raw
    )
